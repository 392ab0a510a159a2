"""Merge the rows of a partial study into an existing ``tables/accuracy_cost.csv``.

A study of some families only (``kinetics-sym accuracy --study --family splitting,flux``)
refreshes or adds their rows and leaves every other row of the table as it was, byte for byte:
the merge works on the lines of the CSV text, not on parsed values (a parse and re-format could
change a float's last digit or a quoted note).

Rows are keyed by (``case``, ``quantity``, ``route``):

* a key of the partial study that the table has: its line is replaced, in place, unless the key
  is in ``keep`` (the reference rows that the partial study only copied from the table itself);
* a new key: inserted after the last line of the same case and the same route group (evaluator,
  ODE, derivation, DSMC, reference), else after the last line of the same case, else at the end,
  in the order the study produced them;
* every other line (header included) is kept.
"""
from __future__ import annotations

import csv
import io
from pathlib import Path

__all__ = ["route_group", "merge_csv", "merge_into"]

KEY = ("case", "quantity", "route")


def route_group(route: str) -> str:
    """evaluator, ode, derivation, dsmc or reference: the group of a route label."""
    if route == "reference":
        return "reference"
    for prefix, group in (("ODE", "ode"), ("derivation", "derivation"), ("DSMC", "dsmc")):
        if route.startswith(prefix):
            return group
    return "evaluator"


def _parse(text: str, source: str) -> tuple[str, list[tuple[tuple, str]]]:
    """(header line, [(key, line)]) of a study CSV; ValueError for another layout."""
    lines = text.splitlines(keepends=True)
    if not lines:
        raise ValueError(f"{source} is empty; allowed: a study table with a header line")
    header = next(csv.reader([lines[0]]))
    missing = [k for k in KEY if k not in header]
    if missing:
        raise ValueError(f"{source}: missing column(s) {missing}; allowed: the columns of "
                         "kinetics_sym.accuracy.study.COLUMNS")
    idx = [header.index(k) for k in KEY]
    out = []
    for n, line in enumerate(lines[1:], start=2):
        fields = next(csv.reader([line]))
        if len(fields) != len(header):
            raise ValueError(f"{source} line {n}: {len(fields)} fields, header has "
                             f"{len(header)} (a note with a line break is not allowed)")
        out.append((tuple(fields[i] for i in idx), line if line.endswith("\n") else line + "\n"))
    return lines[0], out


def merge_csv(old: str, new: str, keep=()) -> str:
    """The merged CSV text of the table ``old`` and the partial study ``new`` (module notes).

    ``keep``: keys (case, quantity, route) whose line in ``old`` wins over ``new``.
    """
    head_old, rows_old = _parse(old, "the existing table")
    head_new, rows_new = _parse(new, "the new rows")
    if head_old != head_new:
        raise ValueError("the existing table has other columns than the study "
                         f"({head_old.strip()[:80]}...); rerun the full study instead")
    keep = {tuple(k) for k in keep}
    merged = [list(r) for r in rows_old]
    where = {key: i for i, (key, _) in enumerate(merged)}
    for key, line in rows_new:
        if key in where:
            if key not in keep:
                merged[where[key]][1] = line
            continue
        case, group = key[0], route_group(key[2])
        same_case = [i for i, (k, _) in enumerate(merged) if k[0] == case]
        same_group = [i for i in same_case if route_group(merged[i][0][2]) == group]
        at = (same_group or same_case or [len(merged) - 1])[-1] + 1
        merged.insert(at, [key, line])
        where = {k: i for i, (k, _) in enumerate(merged)}
    return head_old + "".join(line for _, line in merged)


def merge_into(path, df, keep=(), float_format: str = "%.6g") -> str:
    """Merge the study rows ``df`` into the CSV at ``path`` (written whole if it does not exist);
    returns the text written."""
    path = Path(path)
    buf = io.StringIO()
    df.to_csv(buf, index=False, float_format=float_format)
    new = buf.getvalue()
    text = merge_csv(path.read_text(), new, keep) if path.exists() else new
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)
    return text
