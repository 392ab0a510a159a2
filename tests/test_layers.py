"""The layer rules of docs/architecture.md, read from the import statements of every module."""
import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "kinetics_sym"


def _imports(path: Path) -> set[str]:
    """Absolute module names imported anywhere in ``path`` (function-level imports too)."""
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    package = ".".join(parts[:-1]) if parts[-1] != "__init__" else ".".join(parts[:-1])
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(up + ([base] if base else []))
            out.add(base)
            out.update(f"{base}.{a.name}" for a in node.names)
    return out


def _layer(name: str) -> str:
    parts = name.split(".")
    return parts[1] if len(parts) > 1 and parts[0] == "kinetics_sym" else ""


def _modules(sub: str) -> list[Path]:
    target = PACKAGE / sub
    return sorted(target.rglob("*.py")) if target.is_dir() else [target.with_suffix(".py")]


#: the one documented exception (docs/architecture.md): a moment outside the generated set is
#: derived on demand, and its evaluator printed by the code generator (lazy imports only)
ON_DEMAND = {"numeric/moments.py": {"codegen"}}


@pytest.mark.parametrize("sub, forbidden", [
    ("derive", {"codegen", "generated", "numeric", "pipeline", "cli", "dsmc", "tables"}),
    ("codegen", {"generated", "numeric", "pipeline", "cli", "dsmc"}),
    ("numeric", {"pipeline", "cli", "codegen", "tables"}),
    ("dsmc", {"derive", "codegen", "pipeline", "cli"}),
    ("cache", {"numeric", "pipeline", "cli", "dsmc"}),
])
def test_lower_layers_do_not_import_upper_ones(sub, forbidden):
    for path in _modules(sub):
        allowed = ON_DEMAND.get(path.relative_to(PACKAGE).as_posix(), set())
        bad = {n for n in _imports(path) if _layer(n) in forbidden - allowed}
        assert not bad, f"{path.relative_to(PACKAGE)} imports {sorted(bad)}"


def test_only_pipeline_and_cli_import_the_pipeline():
    for path in PACKAGE.rglob("*.py"):
        layer = path.relative_to(PACKAGE).parts[0]
        if layer in ("pipeline", "cli"):
            continue
        assert not {n for n in _imports(path) if _layer(n) == "pipeline"}, path


def test_generated_modules_import_only_numpy():
    for path in (PACKAGE / "generated").glob("*.py"):
        assert _imports(path) <= {"numpy"}, path.name


def test_derive_uses_no_numpy():
    for path in _modules("derive"):
        assert not {n for n in _imports(path) if n.split(".")[0] in ("numpy", "scipy")}, path
