"""MA production rates and theta_HCS (thesis Table energy_production_rates, Eq. expr_theta_M).

Writes kinetics_sym/generated/production_ma.py and tables/energy_production_rates.{csv,tex},
tables/theta_hcs_ma.{csv,tex}.
Usage: python derivations/production_rates.py [--tables-dir D] [--quiet]
"""
from kinetics_sym.pipeline import run_script

if __name__ == "__main__":
    run_script(["production_rates"])
