"""Tests of calstudy.presentation.scene: the 2D drawing geometry follows the nip geometry of the models.

Also home of :func:`synthetic_trajectory`, a trajectory dataset in the format of
``calstudy.studies.simulation`` (used by ``test_recording.py`` and ``test_recording_entities.py`` too).
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from calstudy.physics.models import get_model
from calstudy.presentation.scene import (
    RollerLayout,
    default_exaggeration,
    layout_from_trajectory,
    nip_view,
    round_down,
    scene,
)

COORDINATES = (
    "x along the paper's travel; y of each roller measured away from the paper; displacements from the prestressed steady state"
)


def synthetic_trajectory(
    model_name: str = "two-roller",
    *,
    duration: float = 0.1,
    rate: float = 2000.0,
    amplitude: float = 2e-6,
    frequency: float = 30.6,
    growth: float = -2.0,
    case: str = "synthetic",
    mode: int = 2,
    overrides: dict[str, float] | None = None,
) -> xr.Dataset:
    """A decaying oscillation ``q = a e^{σt} (c cos ωt + s sin ωt)`` with the model's nip variables.

    Not a solution of the equations of motion (the recording does not care):
    ``q̇`` is its exact derivative, ``nip_force``, ``h_min``, ``s_hat``,
    ``in_contact`` and the sticking-point fractions come from the model at
    each state, as the simulation computes them.
    """
    model = get_model(model_name)
    p = model.parameters(overrides or {})
    n = len(model.dofs)
    t = np.arange(round(duration * rate) + 1) / rate
    rng = np.random.default_rng(7)
    c, s = rng.normal(size=(2, n))
    c, s = c / np.max(np.abs(c)), s / np.max(np.abs(s))
    w = 2 * np.pi * frequency
    env = amplitude * np.exp(growth * t)[:, None]
    cos, sin = np.cos(w * t)[:, None], np.sin(w * t)[:, None]
    q = env * (c * cos + s * sin)
    qdot = growth * q + env * w * (-c * sin + s * cos)
    state = model.nip_state(p, q, qdot)
    forces = model.nip_forces(p, q, qdot)
    with np.errstate(invalid="ignore", divide="ignore"):
        frac = np.stack([np.asarray(f.s_stick) / state.s_hat for f in state.faces], axis=-1)
    frac = np.where(np.asarray(state.in_contact)[:, None], frac, np.nan)
    rollers = ["upper", "lower"] if n == 4 else ["roller"]
    return xr.Dataset(
        data_vars={
            "q": (("time", "dof"), q, {"units": "m", "long_name": "displacement from the steady state"}),
            "qdot": (("time", "dof"), qdot, {"units": "m/s", "long_name": "velocity"}),
            "nip_force": (("time", "dof"), forces, {"units": "N", "long_name": "generalised nip force Q(q, qdot)"}),
            "s_stick_fraction": (
                ("time", "roller"),
                frac,
                {"units": "1", "long_name": "sticking-point position s_stick/s_hat"},
            ),
            "in_contact": (
                ("time",),
                np.asarray(state.in_contact).astype(np.int8),
                {"units": "1", "long_name": "rollers press on the paper"},
            ),
            "h_min": (("time",), np.asarray(state.h_min), {"units": "m", "long_name": "paper thickness at the narrowest point"}),
            "s_hat": (("time",), np.asarray(state.s_hat), {"units": "m", "long_name": "nip length"}),
        },
        coords={
            "time": ("time", t, {"units": "s", "long_name": "simulation time"}),
            "dof": ("dof", list(model.dofs), {"units": "1", "long_name": "degree of freedom"}),
            "roller": ("roller", rollers, {"units": "1", "long_name": "roller"}),
        },
        attrs={
            "model": model_name,
            "case": case,
            "mode": mode,
            "amplitude": amplitude,
            "parameters": json.dumps(p.as_floats()),
            "integrator": "synthetic (closed form)",
            "time_step": 1.0 / rate,
            "coordinates": COORDINATES,
        },
    )


def _thickness_at(outline: np.ndarray, x: float) -> float:
    """Vertical thickness of a closed outline (upper face first, then lower face reversed) at ``x``."""
    n = (len(outline) - 1) // 2
    upper, lower = outline[:n], outline[n : 2 * n][::-1]
    return float(np.interp(x, upper[:, 0], upper[:, 1]) - np.interp(x, lower[:, 0], lower[:, 1]))


def test_round_down_states_a_short_factor_not_above_the_value():
    for v in (1.0, 9.99, 34567.8, 1.234e-7, 100.0):
        r = round_down(v)
        assert r <= v * (1 + 1e-12)
        assert r > 0.9 * v
        assert len(f"{r:.10e}".split("e")[0].rstrip("0").replace(".", "")) <= 2
    with pytest.raises(ValueError, match="positive"):
        round_down(0.0)


def test_steady_circles_touch_the_paper_faces_at_h0():
    # Independent of the code's centre formula: the gap between the circles on
    # the vertical through the centres is h0 in the steady state.
    layout = RollerLayout(names=("upper", "lower"), radii=np.array([0.345, 0.483]), h0=20e-6, h1=150e-6)
    c = layout.steady_centres()
    gap = (c[0, 1] - layout.radii[0]) - (c[1, 1] + layout.radii[1])
    assert gap == pytest.approx(20e-6, rel=1e-9)
    assert (c[0, 1] - layout.radii[0]) == pytest.approx(-(c[1, 1] + layout.radii[1]), abs=1e-15)  # mid-plane y = 0


@pytest.mark.parametrize("model_name", ["two-roller", "single-slip"])
def test_default_exaggeration_draws_the_largest_displacement_as_five_percent_of_the_smaller_radius(model_name):
    ds = synthetic_trajectory(model_name, amplitude=3e-6)
    sc = scene(ds)
    view = sc.rollers
    drawn = np.max(np.linalg.norm(view.centres - view.steady_centres[None], axis=-1))
    r_min = float(np.min(sc.layout.radii))
    assert 0.045 * r_min <= drawn <= 0.05 * r_min * (1 + 1e-9)
    # Drawn displacement = E × true displacement, along the roller's own axes (lower y points down).
    q = ds["q"].values
    e = view.exaggeration
    np.testing.assert_allclose(view.centres[:, 0, 0] - view.steady_centres[0, 0], e * q[:, 0], rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(view.centres[:, 0, 1] - view.steady_centres[0, 1], e * q[:, 1], rtol=1e-7, atol=1e-12)
    if model_name == "two-roller":
        np.testing.assert_allclose(view.centres[:, 1, 1] - view.steady_centres[1, 1], -e * q[:, 3], rtol=1e-7, atol=1e-12)


def test_explicit_exaggeration_is_used_and_bad_values_are_refused():
    ds = synthetic_trajectory(duration=0.01)
    assert scene(ds, exaggeration=1000.0).rollers.exaggeration == 1000.0
    with pytest.raises(ValueError, match="exaggeration"):
        scene(ds, exaggeration=-1.0)
    layout = layout_from_trajectory(ds)
    assert default_exaggeration(layout, np.zeros((3, 4))) == 1.0


@pytest.mark.parametrize("model_name", ["two-roller", "single-slip", "two-roller-stick"])
def test_paper_outline_has_h_min_at_the_narrowest_point_and_h1_at_the_entry(model_name):
    # h_min and s_hat come from the model (Eq. (12) along the line of centres);
    # the outline is built from the roller circles' vertical gap: two routes.
    ds = synthetic_trajectory(model_name, amplitude=5e-6, duration=0.05)
    sc = scene(ds)
    layout = sc.layout
    x_n = layout.narrowest_x(ds["q"].values)
    for i in range(0, ds.sizes["time"], 7):
        outline = sc.nip.paper[i]
        assert np.all(outline[0] == outline[-1])  # closed
        assert _thickness_at(outline, float(x_n[i])) == pytest.approx(float(ds["h_min"][i]), abs=1e-12)
        x_entry = float(x_n[i] - ds["s_hat"][i])
        assert _thickness_at(outline, x_entry) == pytest.approx(layout.h1, abs=2e-10)
        assert _thickness_at(outline, sc.nip.x_range[0]) == pytest.approx(layout.h1, abs=2e-10)  # upstream
        assert _thickness_at(outline, sc.nip.x_range[1]) == pytest.approx(float(ds["h_min"][i]), abs=1e-12)  # downstream
        # In the nip the paper faces lie on the roller surfaces.
        surf = sc.nip.surfaces[i]
        x_mid = 0.5 * (x_entry + x_n[i])
        top = np.interp(x_mid, surf[0, :, 0], surf[0, :, 1])
        assert np.interp(x_mid, outline[: len(outline) // 2, 0], outline[: len(outline) // 2, 1]) == pytest.approx(
            top, abs=0.02 * layout.h1
        )  # surfaces sampled coarsely across the window


def test_sticking_point_drawn_at_its_fraction_of_the_nip_on_its_roller():
    # A sticking point inside the nip on the upper roller (slip between 0 and the driving threshold).
    model = get_model("two-roller")
    p0 = model.parameters()
    threshold = float(model.driving_threshold(p0)[0])
    ds = synthetic_trajectory(overrides={"slip1": 0.4 * threshold}, amplitude=1e-6, duration=0.02)
    frac = ds["s_stick_fraction"].values
    assert np.all((frac[:, 0] > 0.05) & (frac[:, 0] < 0.95)), "the test needs a sticking point inside the nip"
    nip = scene(ds).nip
    layout = layout_from_trajectory(ds)
    x_n = layout.narrowest_x(ds["q"].values)
    np.testing.assert_allclose(nip.sticking[:, 0, 0], x_n - frac[:, 0] * ds["s_hat"].values, rtol=0, atol=1e-15)
    # On the upper roller's circle: distance from its centre equals r1.
    centres = layout.centres(ds["q"].values)
    dist = np.linalg.norm(nip.sticking[:, 0, :] - centres[:, 0, :], axis=-1)
    np.testing.assert_allclose(dist, layout.radii[0], rtol=0, atol=1e-12)


def test_lift_off_draws_free_paper_of_thickness_h1_and_no_sticking_points():
    layout = RollerLayout(names=("upper", "lower"), radii=np.array([0.345, 0.483]), h0=20e-6, h1=150e-6)
    q = np.array([[0.0, 100e-6, 0.0, 60e-6], [0.0, -10e-6, 0.0, 0.0]])  # lifted off, then in contact
    s_hat = np.array([0.0, 7.8e-3])
    view = nip_view(layout, q, s_hat, np.array([0, 1]), np.array([[np.nan, np.nan], [0.0, 1.0]]))
    assert _thickness_at(view.paper[0], 0.0) == pytest.approx(150e-6, rel=1e-12)
    assert _thickness_at(view.paper[0], view.x_range[0]) == pytest.approx(150e-6, rel=1e-12)
    assert np.all(np.isnan(view.sticking[0]))
    # Free paper sits inside the gap: both faces clear of the rollers.
    surf = view.surfaces[0]
    n = (len(view.paper[0]) - 1) // 2
    assert np.all(np.interp(surf[0, :, 0], view.paper[0][:n, 0], view.paper[0][:n, 1]) < surf[0, :, 1])
    assert np.all(view.paper[0][n : 2 * n, 1].min() > np.interp(0.0, surf[1, :, 0], surf[1, :, 1]) - 1e-15)
    # In contact: upper sticking point at the narrowest point (fraction 0), lower at the entry (fraction 1).
    assert view.sticking[1, 0, 0] == pytest.approx(layout.narrowest_x(q[1]), abs=1e-15)
    assert view.sticking[1, 1, 0] == pytest.approx(layout.narrowest_x(q[1]) - 7.8e-3, abs=1e-15)


def test_layout_errors_name_the_missing_parameter():
    ds = synthetic_trajectory(duration=0.005)
    params = json.loads(ds.attrs["parameters"])
    del params["r2"]
    ds.attrs["parameters"] = json.dumps(params)
    with pytest.raises(ValueError, match="'r2'"):
        layout_from_trajectory(ds)
