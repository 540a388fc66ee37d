"""Compare two study runs: every variable of every ``results/**/*.nc`` and ``reports/verification.csv``.

    .venv/bin/python scripts/compare_results.py OLD_DIR NEW_DIR [--rtol 1e-10] [--quiet] [--under verification ...]

``OLD_DIR`` and ``NEW_DIR`` are working directories of two runs (each holding ``results/`` and
``reports/``, e.g. the clones ``scripts/time_default_study.sh`` leaves). A speed-up must change no
result (issue 12): the two runs must hold the same datasets, each with the same variables,
dimensions, coordinates and attributes, and the values must agree to ``rtol`` relative.

Agreement of two numbers ``a``, ``b`` (NaN agrees with NaN only, ±inf with itself):
``|a - b| <= rtol · max(|a|, |b|)`` — or, for an element near a zero crossing of a variable that
changes sign (a trajectory through the steady state, a margin through 0), ``|a - b| <= rtol · S``
with ``S`` the variable's largest magnitude over both runs (so an element of size 1e-20 in a
variable of size 1 is not judged on its own digits). Integers, booleans, strings and times agree
exactly. Attributes agree as strings, apart from ``history`` and ``wall_time_s`` (the command line
and the wall clock, different in every run) and attributes that hold the run's own directory.
The CSV is compared cell by cell with the same rule (numbers) or exactly (text).

Prints one line per difference and a summary (files, variables, values compared; the largest
relative difference found and where); exits 1 if anything differs, else 0.
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

#: Global attributes that differ in every run.
VOLATILE_ATTRIBUTES = ("history", "wall_time_s")


class Comparison:
    """Collects differences and the largest relative difference."""

    def __init__(self, rtol: float, old_root: Path, new_root: Path) -> None:
        self.rtol = rtol
        self.roots = (str(old_root), str(new_root))
        self.differences: list[str] = []
        self.files = self.variables = self.values = 0
        self.worst = (0.0, "")

    def differ(self, message: str) -> None:
        self.differences.append(message)

    def numbers(self, where: str, a: np.ndarray, b: np.ndarray) -> None:
        """Compare two float or complex arrays of one shape with the rule of the module docstring."""
        a = np.asarray(a)
        b = np.asarray(b)
        self.values += a.size
        if a.size == 0:
            return
        nan_a, nan_b = np.isnan(a), np.isnan(b)
        if np.any(nan_a != nan_b):
            self.differ(f"{where}: NaN at {int(np.sum(nan_a != nan_b))} element(s) in one run only")
        finite = np.isfinite(a) & np.isfinite(b)
        inf_mismatch = ~finite & ~nan_a & ~nan_b & (a != b)
        if np.any(inf_mismatch):
            self.differ(f"{where}: infinite values differ at {int(np.sum(inf_mismatch))} element(s)")
        if not np.any(finite):
            return
        fa, fb = a[finite], b[finite]
        diff = np.abs(fa - fb)
        size = np.maximum(np.abs(fa), np.abs(fb))
        scale = float(np.max(size))
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(size > 0, diff / size, 0.0)
        ok = (diff <= self.rtol * size) | (diff <= self.rtol * scale)
        # the largest relative difference, judged as the pass rule does (element or variable scale)
        judged = np.minimum(rel, diff / scale) if scale > 0 else rel
        i = int(np.argmax(judged))
        if judged[i] > self.worst[0]:
            self.worst = (float(judged[i]), where)
        if not np.all(ok):
            bad = int(np.sum(~ok))
            self.differ(
                f"{where}: {bad} of {fa.size} value(s) differ by more than rtol = {self.rtol:g} "
                f"(largest relative difference {float(judged[i]):.3g}: {fa[i]!r} vs {fb[i]!r})"
            )

    def arrays(self, where: str, a: np.ndarray, b: np.ndarray) -> None:
        if a.shape != b.shape:
            self.differ(f"{where}: shape {a.shape} vs {b.shape}")
            return
        if a.dtype.kind in "fc" and b.dtype.kind in "fc":
            self.numbers(where, a, b)
            return
        self.values += a.size
        if a.dtype.kind != b.dtype.kind:
            self.differ(f"{where}: dtype {a.dtype} vs {b.dtype}")
            return
        if not np.array_equal(a, b):
            self.differ(f"{where}: {int(np.sum(a != b))} of {a.size} value(s) differ (exact comparison, {a.dtype})")

    def attributes(self, where: str, a: dict, b: dict, *, volatile: tuple[str, ...] = ()) -> None:
        def keep(attrs: dict, root: str) -> dict:
            return {k: str(v).replace(root, "<run>") for k, v in attrs.items() if k not in volatile}

        ka, kb = keep(a, self.roots[0]), keep(b, self.roots[1])
        for key in sorted(set(ka) | set(kb)):
            if ka.get(key) != kb.get(key):
                self.differ(f"{where}: attribute {key!r} differs: {ka.get(key)!r:.120} vs {kb.get(key)!r:.120}")

    def datasets(self, name: str, a: xr.Dataset, b: xr.Dataset) -> None:
        self.files += 1
        names_a, names_b = set(a.variables), set(b.variables)
        for missing in sorted(names_a ^ names_b):
            self.differ(f"{name}: variable {missing!r} in {'the old' if missing in names_a else 'the new'} run only")
        for var in sorted(names_a & names_b):
            va, vb = a[var], b[var]
            where = f"{name}:{var}"
            self.variables += 1
            if va.dims != vb.dims:
                self.differ(f"{where}: dims {va.dims} vs {vb.dims}")
                continue
            self.arrays(where, np.asarray(va.values), np.asarray(vb.values))
            self.attributes(where, dict(va.attrs), dict(vb.attrs))
        self.attributes(name, dict(a.attrs), dict(b.attrs), volatile=VOLATILE_ATTRIBUTES)

    def table(self, name: str, a: Path, b: Path) -> None:
        self.files += 1
        with a.open(newline="") as fa, b.open(newline="") as fb:
            rows_a, rows_b = list(csv.reader(fa)), list(csv.reader(fb))
        if len(rows_a) != len(rows_b):
            self.differ(f"{name}: {len(rows_a)} vs {len(rows_b)} lines")
            return
        if rows_a and rows_a[0] != rows_b[0]:
            self.differ(f"{name}: header differs")
            return
        header = rows_a[0] if rows_a else []
        for col, key in enumerate(header):
            self.variables += 1
            cells_a = [r[col] for r in rows_a[1:]]
            cells_b = [r[col] for r in rows_b[1:]]
            try:
                num_a = np.array([float(c) if c != "" else math.nan for c in cells_a])
                num_b = np.array([float(c) if c != "" else math.nan for c in cells_b])
            except ValueError:
                self.values += len(cells_a)
                bad = sum(x != y for x, y in zip(cells_a, cells_b, strict=True))
                if bad:
                    self.differ(f"{name}:{key}: {bad} cell(s) differ (text)")
                continue
            self.numbers(f"{name}:{key}", num_a, num_b)


def _datasets(root: Path, under: Sequence[str]) -> set[Path]:
    folders = [root / "results" / u for u in under] if under else [root / "results"]
    files = {p for folder in folders for p in folder.rglob("*.nc")}
    files |= {root / "results" / f"{u}.nc" for u in under if (root / "results" / f"{u}.nc").is_file()}
    return {p.relative_to(root) for p in files}


def compare(old: Path, new: Path, rtol: float, under: Sequence[str] = ()) -> Comparison:
    """Compare the results of the runs in ``old`` and ``new`` (only ``results/<u>`` and ``results/<u>.nc`` if ``under``)."""
    out = Comparison(rtol, old, new)
    files_a = _datasets(old, under)
    files_b = _datasets(new, under)
    for missing in sorted(files_a ^ files_b):
        out.differ(f"{missing}: in {'the old' if missing in files_a else 'the new'} run only")
    for rel in sorted(files_a & files_b):
        with xr.open_dataset(old / rel, decode_timedelta=False) as a, xr.open_dataset(new / rel, decode_timedelta=False) as b:
            out.datasets(str(rel), a.load(), b.load())
    csv_rel = Path("reports") / "verification.csv"
    if (old / csv_rel).exists() != (new / csv_rel).exists():
        out.differ(f"{csv_rel}: in one run only")
    elif (old / csv_rel).exists():
        out.table(str(csv_rel), old / csv_rel, new / csv_rel)
    else:
        out.differ(f"{csv_rel}: in neither run")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("old", type=Path, help="working directory of the first run (results/, reports/)")
    parser.add_argument("new", type=Path, help="working directory of the second run")
    parser.add_argument("--rtol", type=float, default=1e-10, help="relative tolerance (default 1e-10)")
    parser.add_argument("--quiet", action="store_true", help="print the summary only")
    parser.add_argument(
        "--under", action="append", default=[], help="compare only results/UNDER/** and results/UNDER.nc (repeatable)"
    )
    args = parser.parse_args(argv)
    for root in (args.old, args.new):
        if not (root / "results").is_dir():
            parser.error(f"{root} has no results/ folder")
    result = compare(args.old.resolve(), args.new.resolve(), args.rtol, args.under)
    if not args.quiet:
        for line in result.differences:
            print(line)
    worst, where = result.worst
    print(
        f"{result.files} files, {result.variables} variables, {result.values} values compared; "
        f"largest relative difference {worst:.3g}{f' ({where})' if where else ''}; "
        f"{len(result.differences)} difference(s) beyond rtol = {args.rtol:g}"
    )
    return 1 if result.differences else 0


if __name__ == "__main__":
    sys.exit(main())
