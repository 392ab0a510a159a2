"""kinetics-sym: symbolic-numeric workbench for granular gases of inelastic rough hard particles.

The public numeric API is re-exported here and never imports SymPy.
"""
__version__ = "0.1.0"

from kinetics_sym.numeric import (  # noqa: E402
    QUANTITIES,
    collisional_moment,
    evaluate,
    h_theta,
    list_quantities,
    register_quantity,
    theta_hcs,
    xi_r,
    xi_t,
    zeta,
    zeta_Omega,
)

__all__ = [
    "QUANTITIES", "collisional_moment", "evaluate", "h_theta", "list_quantities",
    "register_quantity", "theta_hcs", "xi_r", "xi_t", "zeta", "zeta_Omega",
]
