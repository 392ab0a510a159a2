"""Collisional integrals as two-body averages (thesis Table EPR_2body).

Writes tables/epr_2body.{csv,tex}.
Usage: python derivations/two_body.py [--tables-dir DIR] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["two_body"])
