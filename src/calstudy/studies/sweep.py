"""The sweep's linear stage: grids, chunked eigenanalysis, the merge with tracked modes and critical values.

One idea: the linear stage of a declared sweep, so longer than most modules. A sweep is
declared (in ``config/*.yaml``), not coded: a model, base parameters, and one or two axes, each
setting one or several parameter keys (absolute values, or factors on the base values;
:mod:`calstudy.data.axes`). The pipeline's stages map onto these functions:

* :func:`sweep_spec_from_config` — parse and validate a config entry (every grid point's
  parameters are checked; errors name ``sweeps.<name>...``; :mod:`calstudy.data.axes`).
* :func:`grid_dataset` — the parameter grid as a Dataset.
* :func:`linear_chunk` — eigenanalysis of one chunk of the flattened grid
  (chunks make a large sweep spread over cluster jobs; :mod:`calstudy.studies.sweep_points`).
* :func:`assemble_linear` — merge the chunks, follow the modes through the
  sweep (:mod:`calstudy.numerics.tracking`), and locate where growth rates cross zero
  by root-finding on the linearised model (STUDY §5, :mod:`calstudy.studies.critical`), not by
  reading the grid.
* :func:`nominal_dataset` — the eigenvalues of one parameter point.

Every linear and nominal dataset says where the model can be believed (issue 8): the
model's premises (:mod:`calstudy.physics.premises`) at the steady state of every point,
``premise_margin`` (dims ``(*axes, premise)``, > 0: holds) and ``valid`` (1: every premise
holds), the quasi-stationary premise judged for each point's least stable mode (the mode that
decides the point's stability, :func:`calstudy.numerics.eigen.least_stable_frequency_hz`);
``mode_valid`` (dims ``(*axes, mode)``)
judges each mode on its own: every other premise holds and the mode's own period satisfies
the quasi-stationary premise (Sec. 2 argues per mode; at Table 1 the ~185 Hz nip mode sits at
the paper's ratio of ten, see ``docs/premises.md``). A one-axis sweep also stores
``critical_min_margin``, the smallest margin at each root-found critical value, the premises
re-evaluated at the root (not at the nearest grid point), the quasi-stationary one with the
crossing mode's frequency.

Examples
--------
>>> entry = {"model": "two-roller", "axes": [
...     {"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.5, "stop": 2.0, "num": 4}]}
>>> spec = sweep_spec_from_config("bedding", entry)
>>> grid = grid_dataset(spec)
>>> lin = assemble_linear(grid, [linear_chunk(grid, 0, 2), linear_chunk(grid, 1, 2)])
>>> lin["growth_rate"].dims
('kby_scale', 'mode')
"""

from __future__ import annotations

import contextlib
import math
import os
from collections.abc import Iterator, Mapping, Sequence
from typing import Any

import numpy as np
import xarray as xr

import calstudy.data  # noqa: F401  (registers the ds.calstudy accessor)
from calstudy.data.axes import SweepSpec, sweep_spec_from_config
from calstudy.data.netcdf import open_dataset
from calstudy.data.schema import (
    axis_variable,
    boundary_variable,
    build_dataset,
    critical_value_variable,
    parameter_variable,
)
from calstudy.numerics.eigen import eigenanalysis, least_stable_frequency_hz, roundoff_tolerance
from calstudy.numerics.linearization import linearize
from calstudy.numerics.tracking import track_modes, track_rows
from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import Parameters
from calstudy.physics.premises import applicable_premises
from calstudy.studies.critical import critical_values, stability_boundary
from calstudy.studies.sweep_points import (
    BLOCK,
    eigen_block,
    grid_blocks,
    grid_mode_validity,
    grid_premise_margins,
    mode_label,
    mode_validity,
    premise_margins,
    reference_index,
)

__all__ = [
    "COORDINATES",
    "assemble_linear",
    "grid_dataset",
    "linear_chunk",
    "nominal_dataset",
    "spec_from_grid",
    "sweep_spec_from_config",
]

COORDINATES = (
    "x along the paper's travel; y of each roller measured away from the paper "
    "(upper roller up, lower roller down); displacements from the prestressed steady state"
)
#: Grid points evaluated at once by :func:`grid_dataset` (bounds the memory of the check of every point).
GRID_BLOCK = 2**16
#: Grid points of a stability map whose mode shapes a chunk holds at once (rows tracked together).
ROW_BLOCK_POINTS = 2**18


def spec_from_grid(grid: xr.Dataset) -> SweepSpec:
    """The :class:`SweepSpec` stored in a grid (or linear) dataset's ``sweep_spec`` attribute.

    Raises
    ------
    calstudy.data.schema.DatasetFormatError
        If the attribute is missing or malformed (naming it and the file).
    """
    return grid.calstudy.sweep_spec


def grid_dataset(spec: SweepSpec) -> xr.Dataset:
    """The parameter grid: axis coordinates and every model parameter on the grid.

    The points are evaluated (and so checked: :meth:`calstudy.physics.models.NipModel.parameters`)
    in blocks of :data:`GRID_BLOCK`, which bounds the memory of the check's steady states.

    Raises
    ------
    calstudy.physics.parameters.ParameterError
        A point the model refuses.
    """
    model = get_model(spec.model)
    dims = tuple(a.name for a in spec.axes)
    data = {s.key: np.empty(spec.shape) for s in model.specs}
    flat = {key: values.reshape(-1) for key, values in data.items()}
    for sl, p in grid_blocks(spec, GRID_BLOCK):
        for key, values in flat.items():
            values[sl] = np.asarray(p[key], float)
    return build_dataset(
        "grid",
        data,
        {a.name: a.values for a in spec.axes},
        {"model": spec.model, "sweep": spec.name, "sweep_spec": spec, "coordinates_convention": COORDINATES},
        axes=dims,
        variables=[*(axis_variable(a) for a in spec.axes), *(parameter_variable(s) for s in model.specs)],
    )


def _chunk_parameters(grid: xr.Dataset, model: NipModel, start: int, stop: int) -> dict[str, np.ndarray]:
    """Every model parameter at the flat (C-order) grid points ``start <= point < stop``, flat.

    Reads only the rows of the grid that hold them (a lazily opened grid is read in part).
    """
    dims = grid[model.specs[0].key].dims
    inner = int(np.prod([grid.sizes[d] for d in dims[1:]]))
    r0, r1 = start // inner, -(-stop // inner)
    out = {}
    for s in model.specs:
        rows = np.asarray(grid[s.key].isel({dims[0]: slice(r0, r1)}).values, float).reshape(-1)
        out[s.key] = rows[start - r0 * inner : stop - r0 * inner]
    return out


def linear_chunk(grid: xr.Dataset, index: int = 0, count: int = 1) -> xr.Dataset:
    """Eigenanalysis of chunk ``index`` of ``count`` of the flattened grid.

    Returns a Dataset with dims ``(point, mode, dof, premise)``; ``point`` is the flat
    (C-order) grid index. ``premise_margin`` holds the model's premises at each point's
    steady state, the quasi-stationary one judged with the point's least stable mode.

    One axis: the points are split into ``count`` nearly equal parts; each point's eigenvalues
    in LAPACK order (:func:`calstudy.numerics.eigen.eigenanalysis`) with their mode shapes
    (the merge tracks the modes along the whole axis with them).

    Two axes (a stability map): the rows (first axis) are split; the modes are tracked along
    the second axis within each row here (:func:`calstudy.numerics.tracking.track_rows`, the row's first point in LAPACK
    order), so the chunk stores no mode shape per point: ``mode_valid`` per point and mode, and
    the mode shapes at the *anchors* only (``anchor_shape_*``, dim ``anchor``: the first point
    of each row, from which the merge tracks the rows along the first axis, and the reference
    point, which labels the modes).
    """
    if not 0 <= index < count:
        raise ValueError(f"chunk index = {index} is not allowed: 0 <= index < count = {count}")
    model = get_model(grid.calstudy.model)
    spec = spec_from_grid(grid)
    if len(spec.axes) == 2:
        return _map_chunk(grid, spec, model, index, count)
    size = int(np.prod(spec.shape))
    flat = np.array_split(np.arange(size), count)[index]
    n = len(model.dofs)
    lam = np.empty((len(flat), n), complex)
    cond = np.empty((len(flat), n))
    shapes = np.empty((len(flat), n, n), complex)
    names = applicable_premises(model)
    margin = np.empty((len(flat), len(names)))
    values = _chunk_parameters(grid, model, int(flat[0]), int(flat[-1]) + 1) if len(flat) else {}
    for start in range(0, len(flat), BLOCK):
        sel = slice(start, start + BLOCK)
        p = Parameters(model.name, model.specs, {k: v[sel] for k, v in values.items()})  # checked by the grid job
        out = eigen_block(model, p, len(flat))
        m_sel = len(out["lam"])
        lam[start : start + m_sel] = out["lam"]
        cond[start : start + m_sel] = out["cond"]
        shapes[start : start + m_sel] = out["shapes"]
        _, m = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(out["lam"])[:, None])
        margin[start : start + m_sel] = np.broadcast_to(m, (m_sel, len(names)))
    return build_dataset(
        "linear_chunk",
        {
            "eigenvalue_real": lam.real,
            "eigenvalue_imag": lam.imag,
            "condition_number": cond,
            "mode_shape_real": shapes.real,
            "mode_shape_imag": shapes.imag,
            "premise_margin": margin,
        },
        {"point": flat, "mode": np.arange(n), "dof": list(model.dofs), "premise": list(names)},
        {"model": model.name, "sweep": grid.calstudy.get("sweep", ""), "chunk": f"{index}/{count}"},
    )


#: How a map chunk orders its modes (the ``mode_tracking`` attribute of its dataset).
ROW_TRACKING = "tracked along the second axis within each row from the row's first point (LAPACK order there)"


def _map_chunk(grid: xr.Dataset, spec: SweepSpec, model: NipModel, index: int, count: int) -> xr.Dataset:
    """:func:`linear_chunk` of a two-axis sweep: whole rows, modes tracked along each row, shapes at the anchors only."""
    n0, n1 = spec.shape
    rows = np.array_split(np.arange(n0), count)[index]
    r0, r1 = (int(rows[0]), int(rows[-1]) + 1) if len(rows) else (0, 0)
    n = len(model.dofs)
    names = applicable_premises(model)
    npts = (r1 - r0) * n1
    lam = np.empty((npts, n), complex)
    cond = np.empty((npts, n))
    modes_ok = np.empty((npts, n), np.int8)
    margin = np.empty((npts, len(names)))
    ref = reference_index(spec)
    anchors = [i * n1 for i in range(r0, r1)]
    if r0 <= ref[0] < r1 and ref[1] != 0:
        anchors.append(ref[0] * n1 + ref[1])
    anchors = sorted(anchors)
    anchor_shapes = np.empty((len(anchors), n, n), complex)
    block_rows = max(1, ROW_BLOCK_POINTS // n1)
    for b0 in range(r0, r1, block_rows):
        b1 = min(b0 + block_rows, r1)
        lo, hi = (b0 - r0) * n1, (b1 - r0) * n1
        values = _chunk_parameters(grid, model, b0 * n1, b1 * n1)
        shapes = np.empty((hi - lo, n, n), complex)  # (point, mode, dof), this block only
        for start in range(0, hi - lo, BLOCK):
            sel = slice(start, start + BLOCK)
            p = Parameters(model.name, model.specs, {k: v[sel] for k, v in values.items()})  # checked by the grid job
            out = eigen_block(model, p, npts)
            at = slice(lo + start, lo + start + len(out["lam"]))
            lam[at], cond[at], shapes[sel] = out["lam"], out["cond"], out["shapes"]
            _, m = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(out["lam"])[:, None])
            margin[at] = np.broadcast_to(m, (len(out["lam"]), len(names)))
            modes_ok[at] = mode_validity(model, p, names, margin[at], np.abs(out["lam"].imag) / (2 * math.pi))
        perm = track_rows(lam[lo:hi].reshape(b1 - b0, n1, n), np.swapaxes(shapes, -1, -2).reshape(b1 - b0, n1, n, n))
        perm = perm.reshape(hi - lo, n)
        lam[lo:hi] = np.take_along_axis(lam[lo:hi], perm, axis=-1)
        cond[lo:hi] = np.take_along_axis(cond[lo:hi], perm, axis=-1)
        modes_ok[lo:hi] = np.take_along_axis(modes_ok[lo:hi], perm, axis=-1)
        for a, flat in enumerate(anchors):
            if b0 * n1 <= flat < b1 * n1:
                k = flat - b0 * n1
                anchor_shapes[a] = shapes[k][perm[k]]
    return build_dataset(
        "linear_chunk",
        {
            "eigenvalue_real": lam.real,
            "eigenvalue_imag": lam.imag,
            "condition_number": cond,
            "mode_valid": modes_ok,
            "premise_margin": margin,
            "anchor_shape_real": anchor_shapes.real,
            "anchor_shape_imag": anchor_shapes.imag,
        },
        {
            "point": np.arange(r0 * n1, r1 * n1),
            "mode": np.arange(n),
            "dof": list(model.dofs),
            "premise": list(names),
            "anchor": np.asarray(anchors, dtype=int),
        },
        {
            "model": model.name,
            "sweep": grid.calstudy.get("sweep", ""),
            "chunk": f"{index}/{count}",
            "mode_tracking": ROW_TRACKING,
        },
    )


ChunkSource = xr.Dataset | str | os.PathLike[str]


@contextlib.contextmanager
def _opened(chunk: ChunkSource) -> Iterator[xr.Dataset]:
    """A chunk given as a dataset, or as a file opened lazily for as long as it is needed."""
    if isinstance(chunk, xr.Dataset):
        yield chunk
    else:
        with open_dataset(chunk) as ds:
            yield ds


def assemble_linear(grid: xr.Dataset, chunks: Sequence[ChunkSource]) -> xr.Dataset:
    """Merge chunks, follow modes through the sweep, locate critical values.

    ``chunks`` are :func:`linear_chunk` datasets or their files; a map's files are read one at a
    time (never all of them at once).

    Returns a Dataset with dims ``(axes..., mode, dof)``: ``growth_rate``,
    ``frequency``, ``damping_ratio``, ``condition_number``,
    ``eigenvalue_imag``, ``max_growth_rate``, ``mode_label``;
    for one axis ``mode_shape_real``/``mode_shape_imag`` and ``critical_value``/``critical_frequency``/
    ``crossing_count`` per mode; for two axes the traced boundary ``boundary_<axis0>``,
    ``boundary_<axis1>`` (a map stores no mode shape per point: they serve the tracking, done
    with them in the chunks, and the mode labels, made here from the reference point's).
    Validity: ``premise_margin`` (axes..., premise), ``valid`` (axes...), ``mode_valid``
    (axes..., mode) and, for one axis, ``critical_min_margin`` per mode (the margins at the
    critical value itself).
    """
    spec = spec_from_grid(grid)
    model = get_model(spec.model)
    n = len(model.dofs)
    if len(spec.axes) == 1:
        parts = []
        for chunk in chunks:
            with _opened(chunk) as c:
                parts.append(c.load())
        raw = xr.concat(parts, dim="point").sortby("point")
        size = int(np.prod(spec.shape))
        if raw.sizes["point"] != size or not np.array_equal(raw["point"].values, np.arange(size)):
            raise ValueError(f"chunks cover {raw.sizes['point']} of {size} grid points (missing or duplicated chunks)")
        lam = (raw["eigenvalue_real"].values + 1j * raw["eigenvalue_imag"].values).reshape((*spec.shape, n))
        cond = raw["condition_number"].values.reshape((*spec.shape, n))
        shapes = (raw["mode_shape_real"].values + 1j * raw["mode_shape_imag"].values).reshape((*spec.shape, n, n))
        perm = track_modes(lam, np.swapaxes(shapes, -1, -2))  # shapes as columns (..., dof, mode) for tracking
        lam = np.take_along_axis(lam, perm, axis=-1)
        cond = np.take_along_axis(cond, perm, axis=-1)
        shapes = np.take_along_axis(shapes, perm[..., None], axis=-2)
        # order the tracked modes by frequency at the reference point
        ref = reference_index(spec)
        order = np.argsort(lam[ref].imag, kind="stable")
        lam, cond, shapes = lam[..., order], cond[..., order], shapes[..., order, :]
        names, margin = _assembled_premises(spec, model, raw, lam)
        modes_ok = grid_mode_validity(spec, model, names, margin, lam)
        ref_shapes = shapes[ref]
    else:
        lam, cond, names, margin, modes_ok, ref_shapes = _merged_map(spec, model, chunks)
        ref = reference_index(spec)
    dims = tuple(a.name for a in spec.axes)
    labels = [mode_label(float(lam[ref][j].imag / (2 * math.pi)), ref_shapes[j], model.dofs) for j in range(n)]
    tol = roundoff_tolerance(lam, cond)
    with np.errstate(divide="ignore", invalid="ignore"):
        zeta = -lam.real / np.abs(lam)
    data: dict[str, Any] = {
        "growth_rate": lam.real,
        "frequency": lam.imag / (2 * math.pi),
        "eigenvalue_imag": lam.imag,
        "damping_ratio": zeta,
        "condition_number": cond,
    }
    if len(spec.axes) == 1:
        data.update(mode_shape_real=shapes.real, mode_shape_imag=shapes.imag)
    data.update(
        {
            "growth_rate_tolerance": tol,
            "max_growth_rate": lam.real.max(axis=-1),
            "mode_label": np.array(labels, dtype=object),
            "premise_margin": margin,
            "valid": np.all(margin > 0, axis=-1).astype(np.int8),
            "mode_valid": modes_ok,
        }
    )
    coords: dict[str, Any] = {a.name: a.values for a in spec.axes}
    coords["mode"] = np.arange(n)
    coords["dof"] = list(model.dofs)
    coords["premise"] = list(names)
    variables = [axis_variable(a) for a in spec.axes]
    attrs: dict[str, Any] = {}
    if len(spec.axes) == 1:
        crit, cfreq, count, crit_margin = critical_values(spec, lam, tol)
        data.update(critical_value=crit, critical_frequency=cfreq, crossing_count=count, critical_min_margin=crit_margin)
        variables.append(critical_value_variable(spec.axes[0]))
    else:
        imax = np.argmax(lam.real, axis=-1)[..., None]
        b0, b1 = stability_boundary(spec, data["max_growth_rate"], np.take_along_axis(tol, imax, axis=-1)[..., 0])
        found = len(b0) > 0
        if not found:
            b0, b1 = np.array([np.nan]), np.array([np.nan])
        a0, a1 = spec.axes
        data[f"boundary_{a0.name}"] = b0
        data[f"boundary_{a1.name}"] = b1
        coords["boundary_point"] = np.arange(len(b0))
        variables += [boundary_variable(a0), boundary_variable(a1)]
        attrs["boundary_found"] = found
    attrs.update(
        model=spec.model,
        sweep=spec.name,
        sweep_spec=spec,
        reference_point={a.name: float(a.values[i]) for a, i in zip(spec.axes, ref, strict=True)},
        coordinates_convention=COORDINATES,
        mode_tracking="optimal assignment on extrapolated-eigenvalue distance and MAC (calstudy.numerics.tracking)",
        critical_values="brentq root-finding on the linearised model between grid points with a sign change",
    )
    return build_dataset("linear", data, coords, attrs, axes=dims, variables=variables)


def _merged_map(
    spec: SweepSpec, model: NipModel, chunks: Sequence[ChunkSource]
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray, np.ndarray, np.ndarray]:
    """The chunks of a map merged one at a time into the grid, the rows relabelled (tracked along the first axis).

    Each chunk's rows are tracked along the second axis from their first point; here the first
    column is tracked along the first axis (:func:`track_modes` with the anchors' shapes, as
    :func:`calstudy.numerics.tracking.track_modes_2d` starts each row) and every row relabelled
    by it, then the modes are ordered by frequency at the reference point.

    Returns ``lam``, ``cond`` (grid, mode), the premise names, ``premise_margin`` (grid, premise),
    ``mode_valid`` (grid, mode) and the reference point's mode shapes ``(mode, dof)``.
    """
    n0, n1 = spec.shape
    size, n = n0 * n1, len(model.dofs)
    names = tuple(applicable_premises(model))
    lam = np.empty((size, n), complex)
    cond = np.empty((size, n))
    margin = np.full((size, len(names)), np.nan)
    modes_ok = np.zeros((size, n), np.int8)
    have_margin, have_modes = True, True
    covered = np.zeros(n0, np.int64)  # chunks holding each row
    anchor_shapes: dict[int, np.ndarray] = {}
    for chunk in chunks:
        with _opened(chunk) as c:
            where = _describe_chunk(c)
            if "anchor" not in c.variables:
                raise ValueError(
                    f"{where} has no anchor_shape_*: not a chunk of a two-axis sweep by this version; run linear_chunk again"
                )
            points = np.asarray(c["point"].values, int)
            if not points.size:
                continue
            lo, hi = int(points[0]), int(points[-1]) + 1
            if lo % n1 or hi % n1 or not np.array_equal(points, np.arange(lo, hi)):
                raise ValueError(f"{where} does not hold whole rows of the {n0} x {n1} grid (points {lo}..{hi - 1})")
            covered[lo // n1 : hi // n1] += 1
            lam[lo:hi] = np.asarray(c["eigenvalue_real"].values) + 1j * np.asarray(c["eigenvalue_imag"].values)
            cond[lo:hi] = c["condition_number"].values
            if "premise_margin" in c and tuple(str(v) for v in c["premise"].values) == names:
                margin[lo:hi] = c["premise_margin"].values
            else:
                have_margin = False
            if "mode_valid" in c:
                modes_ok[lo:hi] = c["mode_valid"].values
            else:
                have_modes = False
            shapes = np.asarray(c["anchor_shape_real"].values) + 1j * np.asarray(c["anchor_shape_imag"].values)
            anchor_shapes.update(zip((int(a) for a in c["anchor"].values), shapes, strict=True))
    if np.any(covered != 1):
        held = int(np.sum(covered)) * n1
        raise ValueError(f"chunks cover {held} of {size} grid points (missing or duplicated chunks)")
    lam, cond, margin, modes_ok = (v.reshape((n0, n1, -1)) for v in (lam, cond, margin, modes_ok))
    first_shapes = np.stack([anchor_shapes[i * n1] for i in range(n0)])  # (row, mode, dof)
    first = track_modes(lam[:, 0], np.swapaxes(first_shapes, -1, -2))
    ref = reference_index(spec)
    order = np.argsort(lam[ref][first[ref[0]]].imag, kind="stable")
    relabel = first[:, order][:, None, :]  # (row, 1, mode): raw column of each final mode
    lam = np.take_along_axis(lam, relabel, axis=-1)
    cond = np.take_along_axis(cond, relabel, axis=-1)
    ref_shapes = anchor_shapes[ref[0] * n1 + ref[1]][relabel[ref[0], 0]]
    if not have_margin:
        names, margin = _assembled_premises(spec, model, xr.Dataset(), lam)
    if have_modes:
        modes_ok = np.take_along_axis(modes_ok, relabel, axis=-1)
    else:
        modes_ok = grid_mode_validity(spec, model, names, margin, lam)
    return lam, cond, names, margin, modes_ok, ref_shapes


def _describe_chunk(chunk: xr.Dataset) -> str:
    """``"chunk i/count of sweep <name> (<file>)"`` for messages about a chunk."""
    source = chunk.encoding.get("source")
    text = f"chunk {chunk.attrs.get('chunk', '?')} of sweep {chunk.attrs.get('sweep', '?')!r}"
    return text + (f" ({source})" if source else "")


def _assembled_premises(spec: SweepSpec, model: NipModel, raw: xr.Dataset, lam: np.ndarray) -> tuple[tuple[str, ...], np.ndarray]:
    """Premise margins on the grid ``(*shape, premise)``: from the chunks, or evaluated here
    for chunks written without them (:func:`calstudy.studies.sweep_points.grid_premise_margins`)."""
    names = applicable_premises(model)
    if "premise_margin" in raw and [str(v) for v in raw["premise"].values] == list(names):
        return tuple(names), raw["premise_margin"].values.reshape((*spec.shape, len(names)))
    return grid_premise_margins(spec, model, lam)


def nominal_dataset(model_name: str, overrides: Mapping[str, float] | None = None) -> xr.Dataset:
    """Eigenvalues of one parameter point, ascending frequency (dims ``mode``, ``dof``), and the
    model's premises at its steady state (``premise_margin``, ``valid``: the quasi-stationary
    premise judged for the least stable mode; ``mode_valid``: each mode judged on its own)."""
    model = get_model(model_name)
    p = model.parameters(dict(overrides or {}))
    system = linearize(model, p)
    eig = eigenanalysis(system)
    n = len(model.dofs)
    lam = eig.eigenvalues[:n]
    shapes = eig.mode_shapes[:, :n].T  # (mode, dof)
    # how one-sided the nip coupling is (Sec. 2: "the contact forces depend exclusively on y")
    x = [i for i, d in enumerate(model.dofs) if d.startswith("x")]
    y = [i for i, d in enumerate(model.dofs) if d.startswith("y")]
    stiffness = np.asarray(system.stiffness)
    labels = [mode_label(float(lam[j].imag / (2 * math.pi)), shapes[j], model.dofs) for j in range(n)]
    freqs = np.abs(lam.imag) / (2 * math.pi)
    names, margin = premise_margins(model, p, frequencies_hz=least_stable_frequency_hz(lam)[None])
    return build_dataset(
        "nominal",
        {
            "growth_rate": lam.real,
            "frequency": lam.imag / (2 * math.pi),
            "damping_ratio": eig.damping_ratio[:n],
            "condition_number": eig.condition[:n],
            "mode_shape_real": shapes.real,
            "mode_shape_imag": shapes.imag,
            "mode_label": np.array(labels, dtype=object),
            "premise_margin": margin,
            "valid": np.int8(np.all(margin > 0)),
            "mode_valid": mode_validity(model, p, names, margin, freqs),
            "nip_coupling_y_from_x": float(np.abs(stiffness[np.ix_(y, x)]).max()),
            "nip_coupling_x_from_y": float(np.abs(stiffness[np.ix_(x, y)]).max()),
        },
        {"mode": np.arange(n), "dof": list(model.dofs), "premise": list(names)},
        {
            "model": model.name,
            "title": model.title,
            "parameters": p.as_floats(),
            "regime": model.regime(p),
            "coordinates_convention": COORDINATES,
        },
    )
