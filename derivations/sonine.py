"""Sonine approximation: smooth HCS a2/a3 and the rough Sonine ODEs (thesis Articles 2 and 5).

Writes kinetics_sym/generated/sonine_hcs.py and tables/sonine_hcs.{csv,tex},
tables/sonine_smooth_hcs.{csv,tex}. Usage: python derivations/sonine.py [--tables-dir D]
[--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["sonine"])
