"""The derivation accounts (``derivations/<topic>.py`` -> ``docs/derivations/<topic>.md``) are
reproducible: building an account again gives the committed page byte for byte, and every
route check of the account passed while it was built (a disagreement raises)."""
from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
#: topics whose script writes an account
ACCOUNTS = sorted(p.stem for p in (ROOT / "docs" / "derivations").glob("*.md"))


def _script(topic):
    spec = importlib.util.spec_from_file_location(f"derivation_{topic}",
                                                  ROOT / "derivations" / f"{topic}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_accounts_exist_for_committed_pages():
    from kinetics_sym.pipeline import TOPICS

    # every derivation topic of the pipeline has its account
    assert {t for t in TOPICS if t != "doc_example"} <= set(ACCOUNTS), sorted(TOPICS)
    for topic in ACCOUNTS:
        assert hasattr(_script(topic), "build"), f"derivations/{topic}.py has no build()"


@pytest.mark.parametrize("topic", ACCOUNTS)
def test_account_regenerates_byte_identical(topic):
    account = _script(topic).build()
    assert account.routes >= 3
    committed = (ROOT / "docs" / "derivations" / f"{topic}.md").read_text()
    assert account.markdown() == committed
