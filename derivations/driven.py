"""Driven states: splitting thermostat (Article 6) and Langevin drag (Articles 1, 4).

Writes kinetics_sym/generated/driven_ma.py.
Usage: python derivations/driven.py [--tables-dir D] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["driven"])
