"""The regeneration pipeline: topic registry, ``kinetics-sym tables``, derivation scripts."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

from kinetics_sym.cli.main import main
from kinetics_sym.pipeline import TOPICS, Stages, Topic, register_topic, select_topics

ROOT = Path(__file__).resolve().parent.parent
CHEAP = ["two_body", "production_rates"]


def test_registry_lists_every_topic_with_its_files():
    assert list(TOPICS) == ["two_body", "production_rates", "moments", "tails", "sonine",
                           "transport"]
    for topic in TOPICS.values():
        assert topic.description and (topic.generated or topic.tables)
        assert (ROOT / "derivations" / f"{topic.name}.py").is_file(), topic.name
    owned = [f for t in TOPICS.values() for f in t.tables]
    assert len(owned) == len(set(owned))


def test_select_topics_keeps_registry_order_and_rejects_unknown_names():
    assert [t.name for t in select_topics(["tails", "two_body"])] == ["two_body", "tails"]
    with pytest.raises(ValueError, match=r"topic='nope' is not allowed; allowed values: two_body"):
        select_topics(["nope"])
    with pytest.raises(ValueError, match="already registered"):
        register_topic(Topic(name="two_body", description="a second one"))


def test_stages_record_sizes_and_times():
    import sympy as sp

    x = sp.Symbol("x")
    stages = Stages()
    assert stages.run("square", lambda: {"a": x**2 + 1}) == {"a": x**2 + 1}
    stages.run("nothing", lambda: 3)
    assert stages.count_ops() == {"square": {"a": 2}}
    assert [r["stage"] for r in stages.records] == ["square", "nothing"]
    assert all(r["seconds"] >= 0 for r in stages.records)


def test_tables_command_writes_deterministic_tables(tmp_path, capsys):
    args = ["tables", "--out", str(tmp_path), "--quiet"] + [a for t in CHEAP
                                                            for a in ("--topic", t)]
    assert main(args) == 0
    out = capsys.readouterr().out
    assert "kinetics-sym tables: 7 file(s) changed" in out
    names = {p.name for p in tmp_path.iterdir()}
    assert names == {f for t in CHEAP for f in TOPICS[t].tables} | {"metadata.json"}
    meta = json.loads((tmp_path / "metadata.json").read_text())
    assert set(meta["topics"]) == set(CHEAP)
    assert "seconds" not in json.dumps(meta) and "python" not in meta
    ops = meta["topics"]["production_rates"]["count_ops"]
    assert ops["derive.production_rates_ma[HD]"]["xi_t"] > 0
    assert main(args) == 0   # a second run writes nothing
    assert "0 file(s) changed" in capsys.readouterr().out


def test_tables_command_rejects_unknown_topic(capsys):
    assert main(["tables", "--topic", "nope", "--quiet"]) == 2
    assert "topic='nope' is not allowed" in capsys.readouterr().err


def test_tables_list_and_script_help():
    assert main(["tables", "--list"]) == 0
    res = subprocess.run([sys.executable, str(ROOT / "derivations" / "two_body.py"), "--help"],
                         capture_output=True, text=True, check=True)
    assert TOPICS["two_body"].description in res.stdout.replace("\n", " ")
    assert "--quiet" in res.stdout
