"""Readable accounts of the derivations: ``derivations/<topic>.py`` -> ``docs/derivations/<topic>.md``.

An :class:`Account` is what a derivation script tells its reader, in order: what is integrated,
which identities are used, where independent routes agree (each agreement is *checked* when the
account is built, through :func:`kinetics_sym.testing.canonicalize`, and a disagreement stops
the script), and the results, printed in the structured LaTeX form of :mod:`kinetics_sym.latex`.
:meth:`Account.markdown` is deterministic (no times, no dates), so the committed pages can be
compared byte for byte with a fresh run (``tests/test_derivation_accounts.py``).

The scripts still regenerate their topic first (``python derivations/<topic>.py``, as before;
``--account-only`` skips it); the regeneration entry point for everything is
``kinetics-sym tables``.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass, field
from pathlib import Path

import sympy as sp

__all__ = ["Account", "ACCOUNTS_DIR", "account_main"]

#: where the accounts are written (docs/derivations/<topic>.md)
ACCOUNTS_DIR = Path(__file__).resolve().parents[2] / "docs" / "derivations"


class RouteDisagreement(AssertionError):
    """Two routes of an account give different expressions."""


@dataclass
class Account:
    """The account of one topic's derivation, built step by step.

    Examples
    --------
    >>> from kinetics_sym.symbols import alpha
    >>> acc = Account("demo", "A demonstration", "Shows the layout of an account.")
    >>> acc.integrate("nothing: 1 - alpha^2 is given", 1 - alpha ** 2)
    >>> acc.route("factored and expanded forms", (1 - alpha) * (1 + alpha), 1 - alpha ** 2)
    >>> acc.route("a wrong claim", 1 - alpha, 1 - alpha ** 2)
    Traceback (most recent call last):
    ...
    kinetics_sym.pipeline.account.RouteDisagreement: a wrong claim: the routes differ by ...
    >>> print(acc.markdown().splitlines()[0])
    # A demonstration
    """

    topic: str
    title: str
    summary: str
    blocks: list = field(default_factory=list)
    routes: int = 0

    # ------------------------------------------------------------------ building
    def section(self, title: str, text: str = "") -> None:
        """Start a section (``## title``) with an optional paragraph."""
        self.blocks.append(f"## {title}\n" + (f"\n{text.strip()}\n" if text else ""))

    def text(self, paragraph: str) -> None:
        """A paragraph of prose."""
        self.blocks.append(paragraph.strip() + "\n")

    def integrate(self, what: str, expr=None) -> None:
        """What is integrated (prose, and the integrand or weight as LaTeX)."""
        self.blocks.append(f"**Integrated:** {what.strip()}\n" +
                           (f"\n$$ {sp.latex(expr)} $$\n" if expr is not None else ""))

    def identity(self, name: str, statement: str, expr=None) -> None:
        """An identity the derivation uses."""
        self.blocks.append(f"**Identity ({name}):** {statement.strip()}\n" +
                           (f"\n$$ {sp.latex(expr)} $$\n" if expr is not None else ""))

    def route(self, claim: str, first, second, detail: str = "") -> None:
        """Check that two routes agree exactly (canonical difference zero) and record it."""
        from kinetics_sym.testing import canonicalize

        pairs = _pairs(first, second)
        for key, a, b in pairs:
            diff = canonicalize(sp.sympify(a) - sp.sympify(b))
            if diff != 0:
                where = f" [{key}]" if key is not None else ""
                raise RouteDisagreement(f"{claim}{where}: the routes differ by {diff}")
        self.routes += 1
        count = f" ({len(pairs)} expressions)" if len(pairs) > 1 else ""
        self.blocks.append(f"- **Agrees:** {claim.strip()}{count}." +
                           (f" {detail.strip()}" if detail else "") + "\n")

    def result(self, name: str, expr, names: dict | None = None, note: str = "") -> None:
        """A result, printed in the structured LaTeX form (named sub-expressions beside it).

        ``expr`` is a derived expression, structured here by :func:`kinetics_sym.latex.structure`
        (with ``names``), or an already structured form (:class:`kinetics_sym.latex.Structured`,
        e.g. a Table EPR_2body row of :func:`kinetics_sym.tables.structured_epr_row`).
        """
        from kinetics_sym.latex import Structured, structure

        form = expr if isinstance(expr, Structured) else structure(expr, names=names)
        self.blocks.append(f"**{name}**" + (f" ({note.strip()})" if note else "") +
                           f"\n\n$$ {form.latex()} $$\n")

    # ------------------------------------------------------------------ output
    def markdown(self) -> str:
        """The account as Markdown (deterministic)."""
        head = (f"# {self.title}\n\n{self.summary.strip()}\n\n"
                f"Written by `python derivations/{self.topic}.py` "
                f"(`--account-only` to skip the regeneration); do not edit by hand. "
                f"{self.routes} independent-route checks passed while it was written.\n")
        return "\n".join([head, *self.blocks]).rstrip() + "\n"

    def write(self, directory: str | Path = ACCOUNTS_DIR) -> Path:
        """Write ``<directory>/<topic>.md`` (only when its text changed); return the path."""
        path = Path(directory) / f"{self.topic}.md"
        path.parent.mkdir(parents=True, exist_ok=True)
        text = self.markdown()
        if not path.is_file() or path.read_text() != text:
            path.write_text(text)
        return path


def _pairs(first, second):
    if isinstance(first, dict):
        if set(first) != set(second):
            raise RouteDisagreement(f"the routes give different keys: {sorted(first)} vs "
                                    f"{sorted(second)}")
        return [(k, first[k], second[k]) for k in sorted(first)]
    if isinstance(first, (list, tuple)):
        return [(i, a, b) for i, (a, b) in enumerate(zip(first, second, strict=True))]
    return [(None, first, second)]


def account_main(topic: str, build, argv=None) -> Path:
    """Command-line driver of ``derivations/<topic>.py``: regenerate, then write the account.

    ``build()`` returns the topic's :class:`Account`. Options: ``--account-only`` (no
    regeneration), ``--docs-dir`` (where the account goes), and the regeneration options of
    :func:`kinetics_sym.pipeline.run_script`.
    """
    from kinetics_sym.pipeline.regenerate import run_script

    parser = argparse.ArgumentParser(add_help=False)
    parser.add_argument("--account-only", action="store_true")
    parser.add_argument("--docs-dir", default=str(ACCOUNTS_DIR))
    known, rest = parser.parse_known_args(argv)
    if not known.account_only:
        run_script([topic], rest)
    path = build().write(known.docs_dir)
    print(f"wrote {path}")
    return path
