"""The disk-cache key covers every derivation module a cached function depends on."""
import importlib
import sys
import textwrap

import pytest
import sympy as sp

from kinetics_sym import cache


def test_closure_of_real_derivation_modules():
    prod = cache.dependency_closure("kinetics_sym.derive.production")
    # production -> moments (top-level import) -> the route modules -> gaussian, symbols
    assert {"kinetics_sym.derive.moments", "kinetics_sym.derive.gaussian",
            "kinetics_sym.derive.collision_rules", "kinetics_sym.symbols"} <= set(prod)
    assert set(cache.dependency_closure("kinetics_sym.derive.moments")) < set(prod)
    # imports inside functions count: tails imports production and rough_sonine lazily
    tails = cache.dependency_closure("kinetics_sym.derive.tails")
    assert {"kinetics_sym.derive.production", "kinetics_sym.derive.rough_sonine"} <= set(tails)
    assert "kinetics_sym.derive.tails" in cache.dependency_closure("kinetics_sym.derive.tails_gain")
    for name in tails:
        assert name.startswith(("kinetics_sym.derive", "kinetics_sym.symbols",
                                "kinetics_sym.model")), name


@pytest.fixture
def fake_package(tmp_path, monkeypatch):
    """A package ``fakederive``: a.f (disk-cached) -> b (imported inside f) -> c; d unrelated."""
    pkg = tmp_path / "fakederive"
    pkg.mkdir()
    files = {
        "__init__.py": "",
        "a.py": """
            from kinetics_sym.cache import disk_cached

            @disk_cached
            def f(n):
                from fakederive.b import value
                return value(n)
            """,
        "b.py": """
            from . import c

            def value(n):
                return c.CONST * n
            """,
        "c.py": "import sympy\nCONST = sympy.Integer(1)\n",
        "d.py": "X = 1\n",
    }
    for name, text in files.items():
        (pkg / name).write_text(textwrap.dedent(text))
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(cache, "KEY_PACKAGES", ("fakederive",))
    monkeypatch.setenv("KINETICS_SYM_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("KINETICS_SYM_NO_DISK_CACHE", raising=False)
    cache._forget_sources()
    yield pkg
    for mod in [m for m in sys.modules if m.startswith("fakederive")]:
        del sys.modules[mod]
    cache._forget_sources()


def _fresh_f():
    """Re-import the fake package (as a new process would) and return its cached f."""
    for mod in [m for m in sys.modules if m.startswith("fakederive")]:
        del sys.modules[mod]
    importlib.invalidate_caches()
    cache._forget_sources()
    return importlib.import_module("fakederive.a").f


def test_editing_a_dependency_changes_the_key_and_the_cached_value(fake_package):
    # ``from . import c`` imports the package (its __init__) and the module c
    assert cache.dependency_closure("fakederive.a") == ("fakederive", "fakederive.a",
                                                        "fakederive.b", "fakederive.c")
    f = _fresh_f()
    key = cache._key(f.__wrapped__, (3,), {})
    assert not cache.is_cached(f, 3)
    assert f(3) == 3
    assert cache.is_cached(f, 3) and not cache.is_cached(f, 4)
    entries = list((fake_package.parent / "cache").glob("f-*.srepr"))
    assert len(entries) == 1
    entries[0].write_text("expr\nInteger(42)")   # mark the stored entry
    # same sources in a new session: the stored entry is used
    assert _fresh_f()(3) == 42
    # negative control: an unrelated module leaves the key alone
    (fake_package / "d.py").write_text("X = 2\n")
    f = _fresh_f()
    assert cache._key(f.__wrapped__, (3,), {}) == key and f(3) == 42
    # a dependency two levels down (c, imported by b only) changes: recomputed, not stale
    (fake_package / "c.py").write_text("import sympy\nCONST = sympy.Integer(5)\n")
    f = _fresh_f()
    assert cache._key(f.__wrapped__, (3,), {}) != key
    assert f(3) == sp.Integer(15)
    # the directly imported module b changes: new key again
    (fake_package / "b.py").write_text("from . import c\n\ndef value(n):\n"
                                       "    return 2 * c.CONST * n\n")
    f = _fresh_f()
    assert f(3) == sp.Integer(30)
    assert len(list((fake_package.parent / "cache").glob("f-*.srepr"))) == 3


def test_is_moment_cached_sees_the_monomial_integral(tmp_path, monkeypatch):
    from kinetics_sym.derive import moments
    from kinetics_sym.derive.moments import collisional_moment, is_moment_cached

    moments._basic_integral.cache_clear()   # results already in memory would skip the disk
    monkeypatch.setenv("KINETICS_SYM_CACHE_DIR", str(tmp_path))
    monkeypatch.delenv("KINETICS_SYM_NO_DISK_CACHE", raising=False)
    assert not is_moment_cached(2, 0, 0, "HD")
    assert is_moment_cached(2, 2, 2, "HD") and is_moment_cached(2, 2, 1, "HS")  # vanish
    collisional_moment(2, 0, 0, "HD")
    assert is_moment_cached(2, 0, 0, "HD") and not is_moment_cached(4, 0, 0, "HD")
