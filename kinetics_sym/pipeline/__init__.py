"""The regeneration pipeline: derive -> codegen -> ``kinetics_sym/generated/`` + ``tables/``.

The pipeline sits above :mod:`kinetics_sym.derive` and :mod:`kinetics_sym.codegen` (and reads
the numeric layer to tabulate values); nothing below imports it. One module per topic builds
that topic's generated modules and tables and registers itself in
:data:`~kinetics_sym.pipeline.registry.TOPICS`:

* :mod:`~kinetics_sym.pipeline.two_body` - Table EPR_2body;
* :mod:`~kinetics_sym.pipeline.production_rates` - MA production rates, theta_HCS;
* :mod:`~kinetics_sym.pipeline.moments` - collisional moments mu_pq^(r);
* :mod:`~kinetics_sym.pipeline.tails` - high-velocity tail exponents;
* :mod:`~kinetics_sym.pipeline.sonine` - Sonine approximation;
* :mod:`~kinetics_sym.pipeline.transport` - NSF transport coefficients (Chapman-Enskog).

A new topic adds ``pipeline/<topic>.py`` and one import line below (the import order is the
regeneration order). :func:`~kinetics_sym.pipeline.regenerate.regenerate` writes the files;
``kinetics-sym tables``, ``derivations/*.py`` and the golden tests use this registry.
"""
from kinetics_sym.pipeline.registry import TOPICS, Stages, Topic, register_topic, select_topics
from kinetics_sym.pipeline import two_body  # noqa: F401  (registers the topics, in this order)
from kinetics_sym.pipeline import production_rates  # noqa: F401
from kinetics_sym.pipeline import moments  # noqa: F401
from kinetics_sym.pipeline import tails  # noqa: F401
from kinetics_sym.pipeline import sonine  # noqa: F401
from kinetics_sym.pipeline import transport  # noqa: F401
from kinetics_sym.pipeline.regenerate import (
    GENERATED_DIR,
    REPO_TABLES_DIR,
    build_generated,
    build_tables,
    regenerate,
    run_script,
)

__all__ = ["TOPICS", "Stages", "Topic", "register_topic", "select_topics", "GENERATED_DIR",
           "REPO_TABLES_DIR", "build_generated", "build_tables", "regenerate", "run_script"]
