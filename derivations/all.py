"""Regenerate everything: generated NumPy modules and tables of every topic (cold: minutes).

Usage: python derivations/all.py [--tables-dir DIR] [--generated-dir DIR]
"""
from kinetics_sym.regenerate import TOPICS, run_script

if __name__ == "__main__":
    run_script(list(TOPICS))
