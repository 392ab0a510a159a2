"""Topic ``two_body``: collisional integrals as two-body averages (thesis Table EPR_2body).

Tables ``epr_2body.{csv,tex}`` from :func:`kinetics_sym.derive.two_body.epr_two_body_table`;
no generated module (the table is symbolic in the reduced coefficients).
"""
from __future__ import annotations

from kinetics_sym import tables
from kinetics_sym.derive import two_body
from kinetics_sym.pipeline.registry import Stages, Topic, register_topic

__all__ = ["TOPIC", "build_tables"]


def build_tables(stages: Stages) -> dict[str, str]:
    """``epr_2body.csv`` and ``epr_2body.tex``."""
    epr = stages.run("derive.epr_two_body_table", two_body.epr_two_body_table)
    return stages.run("tables.epr_2body", tables.format_epr_2body, epr)


TOPIC = register_topic(Topic(
    name="two_body",
    description="Collisional integrals as two-body averages (thesis Table EPR_2body).",
    build_tables=build_tables,
    tables=("epr_2body.csv", "epr_2body.tex"),
))
