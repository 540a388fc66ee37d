"""The layout stored in a recording (Rerun's blueprint): which views, where, with which titles and defaults.

A reference run's (full) recording (:func:`full_blueprint`): 2D views on the left (the rollers with the exaggeration
factor in the title, the nip with the thickness scale), time series on the right (q, q̇, the nip force and
the nip geometry one series at a time, the regime), the time panel on :data:`TIMELINE` in slow motion
(:data:`PLAYBACK_SPEED`). A check recording (:func:`check_blueprint`): the state and regime views only, one
column, the first title naming the reference run's recording. What each view shows: ``docs/recordings.md``.
"""

from __future__ import annotations

import rerun as rr
import rerun.blueprint as rrb
import xarray as xr

from calstudy.data.trajectory import variant
from calstudy.presentation.recording_names import reference_recording
from calstudy.presentation.rerun_columns import TIMELINE
from calstudy.presentation.scene import Scene

__all__ = ["PLAYBACK_SPEED", "TIMELINE", "check_blueprint", "full_blueprint"]

#: Playback speed of the embedded time panel (slow motion).
PLAYBACK_SPEED = 0.05


def _bounds(x_range: tuple[float, float], y_range: tuple[float, float], y_scale: float = 1.0) -> rrb.VisualBounds2D:
    """A 2D view's bounds: the drawing frame's ranges (y up, heights times ``y_scale``) in Rerun's frame (y down)."""
    return rrb.VisualBounds2D(x_range=list(x_range), y_range=[-y_scale * y_range[1], -y_scale * y_range[0]])


def _only(j: int, m: int) -> list:
    """View defaults that show series ``j`` of an entity of ``m`` series (one plot per series of one entity)."""
    return [rr.SeriesLines.from_fields(visible_series=[i == j for i in range(m)])]


def _series_views(dofs: list[str], first_title: str = "displacement q (m)", *, check: bool = False) -> list[rrb.TimeSeriesView]:
    """The time-series views; ``check``: those of a check recording (the state and the regime only)."""
    forces = ", ".join(f"Q_{d}" for d in dofs)
    state = [
        rrb.TimeSeriesView(name=first_title, origin="q"),
        rrb.TimeSeriesView(name="velocity q̇ (m/s)", origin="qdot"),
    ]
    regime = rrb.TimeSeriesView(name="regime (s_stick/s_hat; contact 1, lifted off 0)", origin="regime")
    if check:
        return [*state, regime]
    return [
        *state,
        rrb.TimeSeriesView(name=f"nip force (N): {forces}; one at a time, click the legend", origin="nip_force",
                           defaults=_only(0, len(dofs))),
        regime,
        rrb.TimeSeriesView(name="nip geometry (m): h_min, s_hat; click the legend", origin="nip_geometry",
                           defaults=_only(0, 2)),
    ]


def full_blueprint(trajectory: xr.Dataset, sc: Scene) -> rrb.Blueprint:
    """The full layout of a reference run: 2D views left, time series right."""
    dofs = [str(d) for d in trajectory["dof"].values]
    e, y = sc.rollers.exaggeration, sc.nip.thickness_scale
    spatial = rrb.Vertical(
        rrb.Spatial2DView(
            name=f"rollers (displacements × {e:g})",
            origin="rollers",
            visual_bounds=_bounds(sc.rollers.x_range, sc.rollers.y_range),
        ),
        rrb.Spatial2DView(
            name=f"nip (true geometry, heights × {y:g})",
            origin="nip",
            visual_bounds=_bounds(sc.nip.x_range, sc.nip.y_range, y),
        ),
    )
    series = rrb.Vertical(*_series_views(dofs), row_shares=[2, 2, 2, 2, 1])
    return rrb.Blueprint(
        rrb.Horizontal(spatial, series),  # equal columns: the default, no shares stored
        rrb.TimePanel(timeline=TIMELINE, playback_speed=PLAYBACK_SPEED),
        collapse_panels=False,
    )


def check_blueprint(trajectory: xr.Dataset) -> rrb.Blueprint:
    """The layout of a check recording: the time series only, one column; the first title names the reference."""
    dofs = [str(d) for d in trajectory["dof"].values]
    first = f"displacement q (m) — {variant(trajectory)} check run; rollers and nip: {reference_recording(trajectory)}"
    # equal rows (the default, no shares stored); no time panel state: sim_time is the only timeline,
    # and the slow motion serves the 2D animation, which a check recording does not have
    return rrb.Blueprint(rrb.Vertical(*_series_views(dofs, first, check=True)), collapse_panels=False)
