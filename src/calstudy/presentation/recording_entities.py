"""The entities of a recording and how they are logged: the properties, the series styles, the steady geometry
and the 2D frames.

Entities (``docs/recordings.md`` shows what the viewer makes of them): ``q``, ``qdot``, ``nip_force`` (one
series per degree of freedom each), ``regime/s_stick_fraction/<roller>``, ``regime/in_contact``,
``nip_geometry`` (series h_min, s_hat) — their styles here (:func:`log_static`, :func:`series_style`),
their samples from :class:`~calstudy.presentation.recording_writer.RecordingWriter`; 2D: ``rollers/steady``
(circles and paper), ``rollers/circles`` (moving circles and the line of centres), ``rollers/orbit``
(:func:`log_orbit`, when the run is closed), ``nip/lines`` (per frame: paper outline, roller surfaces, nip entry,
narrowest point), ``nip/sticking`` (:func:`log_frames`); the recording property ``calstudy``.

The drawing frame of :mod:`calstudy.presentation.scene` has y up; Rerun's 2D y points down
(:func:`screen`).
"""

from __future__ import annotations

import functools
import json
import math
from dataclasses import replace

import numpy as np
import pyarrow as pa
import rerun as rr
import xarray as xr

from calstudy import __version__
from calstudy.data.trajectory import variant
from calstudy.presentation.recording_names import reference_recording
from calstudy.presentation.rerun_columns import Column, strips_array, time_index, vec2_array
from calstudy.presentation.scene import Scene

__all__ = ["ROLLER_COLOURS", "log_frames", "log_orbit", "log_static", "scene_rows", "screen", "series_style"]

_DOF_COLOURS = {
    "x": (31, 119, 180),
    "y": (214, 39, 40),
    "x1": (31, 119, 180),
    "y1": (214, 39, 40),
    "x2": (44, 160, 44),
    "y2": (255, 127, 14),
}
ROLLER_COLOURS = {"roller": (31, 119, 180), "upper": (31, 119, 180), "lower": (44, 160, 44)}
_PAPER = (222, 184, 135)
_STEADY = (160, 160, 160)
_NIP = (200, 30, 30)
_THIN = rr.components.Radius.ui_points(0.75)
_LINE = rr.components.Radius.ui_points(1.5)
_DOT = rr.components.Radius.ui_points(5.0)


def screen(points: np.ndarray, y_scale: float = 1.0) -> np.ndarray:
    """Drawing frame (y up) to Rerun's 2D frame (y down), heights multiplied by ``y_scale``."""
    out = np.array(points, dtype=float, copy=True)
    out[..., 1] *= -y_scale
    return out


def series_style(rec: rr.RecordingStream, entity: str, names: list[str], colours: list, **style) -> None:
    """Log the static style of a time-series entity: its series' names and colours, ``style`` (``rr.SeriesLines``)."""
    rec.log(entity, _series_lines(tuple(names), tuple(colours), tuple(sorted(style.items()))), static=True)


# The static archetypes depend on the degrees of freedom, the rollers and the radii only: built once per process
# (rerun converts each archetype's fields to Arrow when it is constructed; logging one reads those arrays).
@functools.lru_cache(maxsize=64)
def _series_lines(names: tuple[str, ...], colours: tuple, style: tuple) -> rr.SeriesLines:
    return rr.SeriesLines(names=list(names), colors=list(colours), **dict(style))


@functools.lru_cache(maxsize=16)
def _moving_styles(radii: tuple[float, ...], rollers: tuple[str, ...]) -> tuple[rr.Ellipses2D, rr.LineStrips2D]:
    """Styles of ``rollers/circles``: the moving circles (true size) and the line of centres."""
    half = np.repeat(np.array(radii)[:, None], 2, axis=1)
    colours = [ROLLER_COLOURS[r] for r in rollers]
    return (
        rr.Ellipses2D.from_fields(half_sizes=half, colors=colours, line_radii=_LINE, labels=list(rollers)),
        rr.LineStrips2D.from_fields(colors=[_NIP], radii=_THIN),
    )


@functools.lru_cache(maxsize=16)
def _nip_styles(rollers: tuple[str, ...]) -> tuple[rr.LineStrips2D, rr.Points2D]:
    """Styles of ``nip/lines`` (its strips in a fixed order: paper outline, roller surfaces, nip marks), ``nip/sticking``."""
    k = len(rollers)
    labels = ["paper", *rollers, "nip entry", "narrowest point"]
    colours = [ROLLER_COLOURS[r] for r in rollers]
    radii = [_LINE] * (1 + k) + [_THIN] * 2
    lines = rr.LineStrips2D.from_fields(colors=[_PAPER, *colours, _NIP, _NIP], radii=radii, labels=labels)
    return lines, rr.Points2D.from_fields(radii=_DOT)


def log_static(rec: rr.RecordingStream, trajectory: xr.Dataset, sc: Scene | None) -> None:
    """Everything that does not change along the run: properties, series styles, steady geometry (``sc``).

    ``sc is None``: a check recording (no 2D views); its properties name the variant and the reference
    run's recording instead of the exaggeration and the thickness scale.
    """
    dofs = [str(d) for d in trajectory["dof"].values]
    rollers = [str(r) for r in trajectory["roller"].values]
    k = len(rollers)
    c = trajectory.calstudy
    drawing = (
        {"exaggeration": float(sc.rollers.exaggeration), "thickness_scale": float(sc.nip.thickness_scale)}
        if sc is not None
        else {"variant": variant(trajectory), "reference_recording": reference_recording(trajectory)}
    )
    # (model, case, mode: in the recording's name; the rerun-sdk version: in the file's store info)
    rec.send_property(
        "calstudy",
        rr.AnyValues(
            amplitude=c.get("amplitude", math.nan),
            integrator=str(c.get("integrator", "")),
            time_step=float(c.get("time_step", math.nan)),
            coordinates=str(c.get("coordinates", "")),
            **drawing,
            calstudy_version=__version__,
            parameters=json.dumps(c.parameters),
        ),
    )
    # q and q̇: one entity per quantity, one series per degree of freedom; nip forces: one entity
    # per degree of freedom (each gets its own plot, since the steady part dwarfs the dynamic one).
    minmax = rr.components.AggregationPolicy.MinMax
    for var, prefix in (("q", ""), ("qdot", "d/dt ")):
        series_style(rec, var, [f"{prefix}{d}" for d in dofs], [_DOF_COLOURS[d] for d in dofs], aggregation_policy=minmax)
    # (s_stick/s_hat: styled with its first value, RecordingWriter._log_series)
    step = rr.components.InterpolationMode.StepAfter
    series_style(rec, "regime/in_contact", ["in contact"], [(0, 0, 0)], interpolation_mode=step)
    if sc is None:  # a check recording: no nip forces, no nip geometry (derived from the state; docs/recordings.md)
        return
    series_style(rec, "nip_force", [f"Q_{d}" for d in dofs], [_DOF_COLOURS[d] for d in dofs], aggregation_policy=minmax)
    series_style(rec, "nip_geometry", ["h_min", "s_hat"], [_NIP, _NIP])

    # rollers view: steady circles and the paper (static); moving circles with the line of centres (styles)
    rv = sc.rollers
    half = np.repeat(rv.radii[:, None], 2, axis=1)
    rec.log(
        "rollers/steady",
        rr.Ellipses2D(centers=screen(rv.steady_centres), half_sizes=half, colors=[_STEADY] * k, line_radii=_THIN),
        rr.LineStrips2D([screen(rv.paper)], colors=[_PAPER], radii=_LINE),
        static=True,
    )
    rec.log("rollers/circles", *_moving_styles(tuple(float(r) for r in rv.radii), tuple(rollers)), static=True)
    lines, sticking = _nip_styles(tuple(rollers))
    rec.log("nip/lines", lines, static=True)
    rec.log("nip/sticking", sticking, static=True)


def scene_rows(sc: Scene, rows: np.ndarray) -> Scene:
    """The scene at the samples ``rows`` of ``sc``: what :func:`~calstudy.presentation.scene.scene` draws from them.

    A scene is drawn sample by sample (each frame from that sample's values; only the views' bounds, not
    logged per frame, depend on all samples), so rows of a scene are the scene of those rows
    (``tests/presentation/test_recording_entities.py`` compares both).
    """
    rv, nv = sc.rollers, sc.nip
    return replace(
        sc,
        time=sc.time[rows],
        rollers=replace(rv, centres=rv.centres[rows], line_of_centres=rv.line_of_centres[rows]),
        nip=replace(nv, paper=nv.paper[rows], surfaces=nv.surfaces[rows], nip_marks=nv.nip_marks[rows],
                    sticking=nv.sticking[rows]),
    )


def log_frames(rec: rr.RecordingStream, sc: Scene, rows: slice) -> None:
    """Send the 2D frames ``rows`` of a scene (one chunk per entity)."""
    times = sc.time[rows]
    n_t = len(times)
    if n_t == 0:
        return
    index = time_index(times)
    rv, nv = sc.rollers, sc.nip
    k = rv.centres.shape[1]
    y = nv.thickness_scale
    rec.send_columns(
        "rollers/circles",
        indexes=[index],
        columns=[
            Column(rr.Ellipses2D.descriptor_centers(), vec2_array(screen(rv.centres[rows])), k),
            Column(rr.LineStrips2D.descriptor_strips(), strips_array(screen(rv.line_of_centres[rows]).reshape(-1, 2),
                                                                     np.full(n_t, rv.line_of_centres.shape[2]))),
        ],
    )
    # per frame, the strips in the order of the static labels: paper outline, roller surfaces, nip entry, narrowest point
    paper = screen(nv.paper[rows], y)  # (T, P, 2)
    surfaces = screen(nv.surfaces[rows], y)  # (T, k, A, 2)
    marks = screen(nv.nip_marks[rows], y)  # (T, 2, 2, 2)
    points = np.concatenate([paper.reshape(n_t, -1, 2), surfaces.reshape(n_t, -1, 2), marks.reshape(n_t, -1, 2)], axis=1)
    lengths = [paper.shape[1]] + [surfaces.shape[2]] * k + [marks.shape[2]] * marks.shape[1]
    rec.send_columns(
        "nip/lines",
        indexes=[index],
        columns=[Column(rr.LineStrips2D.descriptor_strips(), strips_array(points.reshape(-1, 2), np.tile(lengths, n_t)),
                        len(lengths))],
    )
    points = nv.sticking[rows]  # (T, k, 2), NaN where a roller has no sticking point
    present = np.all(np.isfinite(points), axis=-1)
    if np.any(present):
        rgb = np.array([ROLLER_COLOURS[r] for r in sc.layout.names], dtype=np.uint32)
        rgba = (rgb[:, 0] << 24) | (rgb[:, 1] << 16) | (rgb[:, 2] << 8) | np.uint32(255)  # Rerun's Color: 0xRRGGBBAA
        counts = present.sum(axis=1)
        rec.send_columns(
            "nip/sticking",
            indexes=[index],
            columns=[
                Column(rr.Points2D.descriptor_positions(), vec2_array(screen(points[present], y)), counts),
                Column(rr.Points2D.descriptor_colors(),
                       pa.array(np.broadcast_to(rgba, (n_t, k))[present], type=rr.components.ColorBatch._ARROW_DATATYPE),
                       counts),
            ],
        )


def log_orbit(rec: rr.RecordingStream, centres: np.ndarray, rollers: tuple[str, ...]) -> None:
    """Log ``rollers/orbit``: the path of each drawn centre over the run (``centres`` ``(T, k, 2)``, as drawn)."""
    k = centres.shape[1]
    colours = [ROLLER_COLOURS[r] for r in rollers]
    rec.log(
        "rollers/orbit",
        rr.LineStrips2D([screen(centres[:, i, :]) for i in range(k)], colors=colours, radii=_THIN),
        static=True,
    )
