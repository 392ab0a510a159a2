"""Regenerate everything: generated NumPy modules and tables of every topic (cold: minutes).

Usage: python derivations/all.py [--tables-dir DIR] [--generated-dir DIR] [--topic T ...]
[--quiet]. The topics are those of kinetics_sym.pipeline.TOPICS, in their registration order.
"""
from kinetics_sym.pipeline import TOPICS, run_script

if __name__ == "__main__":
    run_script(list(TOPICS), description="Regenerate the generated modules and tables of "
               "every topic.")
