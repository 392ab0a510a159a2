"""kinetics-sym: symbolic-numeric workbench for granular gases of inelastic rough hard particles.

The public numeric API is re-exported here and never imports SymPy.
"""
__all__: list[str] = []
__version__ = "0.1.0"
