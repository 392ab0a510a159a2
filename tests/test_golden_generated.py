"""Golden files: regenerating the generated modules and the tables reproduces the committed bytes.

The generated NumPy modules carry the SymPy version in their header; if a different SymPy is
installed the printed code may legitimately differ, so those comparisons are skipped (with the
reason) instead of failing.
"""
import re
from pathlib import Path

import pytest
import sympy as sp

from kinetics_sym.pipeline import (
    GENERATED_DIR,
    REPO_TABLES_DIR,
    build_generated,
    build_tables,
    regenerate,
)

TABLE_TOPICS = ["two_body", "production_rates"]


def _committed(path: Path) -> str:
    if not path.is_file():
        pytest.fail(f"{path} is not committed; run: python derivations/all.py")
    return path.read_text()


def _require_same_sympy(text: str) -> None:
    match = re.search(r"^SymPy version: (\S+)$", text, re.M)
    if match and match.group(1) != sp.__version__:
        pytest.skip(f"generated with SymPy {match.group(1)}, installed {sp.__version__}")


def test_production_module_is_byte_reproducible():
    committed = _committed(GENERATED_DIR / "production_ma.py")
    _require_same_sympy(committed)
    assert build_generated(["production_rates"])["production_ma.py"] == committed


def test_generated_modules_are_headed_and_sympy_free():
    for path in sorted(GENERATED_DIR.glob("*.py")):
        if path.name == "__init__.py":
            continue
        text = path.read_text()
        assert "DO NOT EDIT" in text and re.search(r"Input SHA-256: [0-9a-f]{64}", text)
        assert "sympy" not in text.split('"""', 2)[2]


def test_tables_are_byte_reproducible():
    files = build_tables(TABLE_TOPICS)
    assert set(files) == {"epr_2body.csv", "epr_2body.tex", "energy_production_rates.csv",
                          "energy_production_rates.tex", "theta_hcs_ma.csv",
                          "theta_hcs_ma.tex"}
    for name, text in files.items():
        assert text == _committed(REPO_TABLES_DIR / name), name


def test_regenerate_writes_identical_files(tmp_path):
    meta = regenerate(TABLE_TOPICS, tables_dir=tmp_path / "tables",
                      generated_dir=tmp_path / "generated", with_generated=True)
    for path in (tmp_path / "tables").glob("*"):
        if path.name != "metadata.json":
            assert path.read_bytes() == (REPO_TABLES_DIR / path.name).read_bytes(), path.name
    gen = (tmp_path / "generated" / "production_ma.py").read_text()
    committed = _committed(GENERATED_DIR / "production_ma.py")
    if re.search(rf"^SymPy version: {re.escape(sp.__version__)}$", committed, re.M):
        assert gen == committed
    assert set(meta["seconds"]) == set(TABLE_TOPICS)


@pytest.mark.slow
def test_moment_modules_are_byte_reproducible():
    files = build_generated(["moments"])
    for name, text in files.items():
        committed = _committed(GENERATED_DIR / name)
        _require_same_sympy(committed)
        assert text == committed, name
