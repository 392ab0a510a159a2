"""NSF transport coefficients by Chapman-Enskog (MA f^(0), first Sonine f^(1)).

Derives the flux-moment relaxation rates (kinetics_sym.derive.flux_rates, pair-invariant
collision integrals of kinetics_sym.derive.pair_moments) and the reduced coefficients eta*,
eta_b*, lambda*, mu*, xi (kinetics_sym.derive.chapman_enskog); writes
kinetics_sym/generated/transport_ma.py and tables/transport_ma.{csv,tex}.
Usage: python derivations/transport.py [--tables-dir D] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["transport"])
