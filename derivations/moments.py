"""Collisional moments mu_pq^(r), Maxwellian, p, q <= 6, r <= 2 (thesis Eq. coll_mom_IRHS_def).

Writes kinetics_sym/generated/moments_ma_hd.py and moments_ma_hs.py (slow when cold).
Usage: python derivations/moments.py [--generated-dir DIR] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["moments"])
