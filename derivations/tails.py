"""High-velocity tail exponents gamma_c, gamma_w, gamma_cw (issue 3, item 4).

Writes kinetics_sym/generated/tails.py and tables/tail_exponents_ma.{csv,tex}.
Usage: python derivations/tails.py [--tables-dir D] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["tails"])
