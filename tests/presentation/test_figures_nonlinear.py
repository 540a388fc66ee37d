"""calstudy.presentation.figures_nonlinear: the plotted points are the stored numbers (read back from the artists)."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest
import xarray as xr
from matplotlib.colors import to_hex
from matplotlib.figure import Figure

from calstudy.data.schema import DatasetFormatError
from calstudy.presentation import figures_nonlinear as fn
from calstudy.presentation import panels_nonlinear, style

# -- helpers ------------------------------------------------------------------------------------


def by_gid(ax, gid: str):
    found = [a for a in [*ax.collections, *ax.lines] if a.get_gid() == gid]
    assert len(found) == 1, f"{gid}: {len(found)} artists"
    return found[0]


def offsets(artist) -> np.ndarray:
    return np.asarray(artist.get_offsets(), float)


def xy(line) -> tuple[np.ndarray, np.ndarray]:
    return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)


def png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=40)
    return buf.getvalue()


def table() -> xr.Dataset:
    """Five rows of two models: row 2 judged absolutely (σ_lin = 0), row 3 growing, row 4 fails the amplitude criterion."""
    models = ["single-slip", "single-slip", "two-roller", "two-roller", "two-roller"]
    s_lin = np.array([-0.031, -0.5, 0.0, 9.8, -0.0124])
    s_nl = s_lin * (1 + np.array([1e-8, -3e-6, 0.0, 2e-3, 4e-7]))
    s_nl[2] = 2e-11
    u = np.array([1e-11, 2e-7, 1e-11, 1e-3, 1e-9])
    absolute = np.array([0, 0, 1, 0, 0])
    rel = np.where(absolute == 1, np.nan, (s_nl - s_lin) / np.abs(np.where(s_lin == 0, 1, s_lin)))
    data = {
        "model": ("row", np.array(models)),
        "case": ("row", np.array(["damped", "damped", "d0", "flutter", "nominal"])),
        "mode": ("row", np.array([0, 1, 0, 2, 2])),
        "growth_rate_linear": ("row", s_lin),
        "growth_rate_nonlinear": ("row", s_nl),
        "growth_rate_uncertainty": ("row", u),
        "growth_rate_relative_difference": ("row", rel),
        "frequency_relative_difference": ("row", np.array([-8e-13, 4e-8, 3e-12, -2e-6, 6e-12])),
        "growth_rate_judged_absolutely": ("row", absolute.astype(np.int8)),
    }
    for flag in ("frequency_pass", "growth_rate_pass", "uncertainty_pass", "step_converged", "amplitude_linear"):
        data[flag] = ("row", np.ones(5, np.int8))
    data["amplitude_linear"][1][4] = 0
    return xr.Dataset(data, coords={"row": np.zeros(5, int)}, attrs={"growth_rate_tolerance": 5e-3, "frequency_tolerance": 1e-4})


# -- verification -------------------------------------------------------------------------------


def test_verification_figure_plots_every_row_and_keeps_the_zero_rows():
    t = table()
    fig = fn.verification_figure(t)
    ax_a, ax_b, ax_c, ax_d = fig.axes[:4]
    # (a) relative rows, |σ| on log axes, split by model and by sign
    decaying = offsets(by_gid(ax_a, "sigma:single-slip:decaying"))
    np.testing.assert_allclose(decaying, np.abs(np.c_[t.growth_rate_linear[:2], t.growth_rate_nonlinear[:2]]))
    growing = offsets(by_gid(ax_a, "sigma:two-roller:growing"))
    np.testing.assert_allclose(growing, [[9.8, float(t.growth_rate_nonlinear[3])]])
    assert by_gid(ax_a, "sigma:two-roller:growing").get_paths()[0] != by_gid(ax_a, "sigma:single-slip:decaying").get_paths()[0]
    assert to_hex(by_gid(ax_a, "sigma:two-roller:decaying").get_facecolor()[0]) == fn.MODEL_COLORS["two-roller"]
    assert ax_a.get_xscale() == ax_a.get_yscale() == "log"
    assert "[1/s]" in ax_a.get_xlabel() and "[1/s]" in ax_a.get_ylabel()
    # (b) the σ_lin = 0 row is not dropped: |Δσ| and its bound 3u
    np.testing.assert_allclose(offsets(by_gid(ax_b, "absolute:difference")), [[0.0, 2e-11]])
    np.testing.assert_allclose(offsets(by_gid(ax_b, "absolute:bound")), [[0.0, 3e-11]])
    assert [tick.get_text() for tick in ax_b.get_xticklabels()] == ["d0:0"]
    # (c) relative difference per row (position), tolerance lines; the absolute row marked at the bottom
    rel = offsets(by_gid(ax_c, "relative:difference"))
    np.testing.assert_array_equal(rel[:, 0], [0, 1, 3, 4])
    np.testing.assert_allclose(rel[:, 1], [1e-8, 3e-6, 2e-3, 4e-7], rtol=1e-6)
    np.testing.assert_allclose(
        offsets(by_gid(ax_c, "relative:uncertainty"))[:, 1],
        np.abs(t.growth_rate_uncertainty / t.growth_rate_linear)[[0, 1, 3, 4]],
    )
    assert xy(by_gid(ax_c, "tolerance:growth_rate"))[1][0] == 5e-3
    assert xy(by_gid(ax_c, "tolerance:uncertainty"))[1][0] == 5e-4
    np.testing.assert_array_equal(offsets(by_gid(ax_c, "absolute:rows"))[:, 0], [2])
    assert ax_c.get_yscale() == "log"
    # (d) frequencies, with the 0.01 % line and every row
    np.testing.assert_allclose(offsets(by_gid(ax_d, "frequency:difference"))[:, 1], np.abs(t.frequency_relative_difference))
    assert xy(by_gid(ax_d, "tolerance:frequency"))[1][0] == 1e-4
    labels = [tick.get_text() for tick in ax_d.get_xticklabels()]
    assert labels == ["damped:0", "damped:1", "d0:0", "flutter:2", "nominal:2"]
    assert png(fig)[:4] == b"\x89PNG"


def test_verification_figure_rings_the_failing_row_in_every_panel():
    t = table()
    fig = fn.verification_figure(t)
    ax_a, _, ax_c, ax_d = fig.axes[:4]
    np.testing.assert_allclose(offsets(by_gid(ax_a, "failing")), [[0.0124, abs(float(t.growth_rate_nonlinear[4]))]])
    np.testing.assert_allclose(offsets(by_gid(ax_c, "failing"))[:, 0], [4])
    np.testing.assert_allclose(offsets(by_gid(ax_d, "failing")), [[4, 6e-12]])
    texts = [x.get_text() for x in ax_c.texts]
    assert texts == ["fails: amplitude linearity"]
    bold = [tick.get_text() for tick in ax_d.get_xticklabels() if tick.get_fontweight() == "bold"]
    assert bold == ["nominal:2"]
    assert "4 meet every criterion" in fig.get_suptitle()


def test_verification_figure_marks_a_failing_zero_row_and_handles_no_absolute_rows():
    t = table()
    t["growth_rate_pass"].values[2] = 0
    fig = fn.verification_figure(t)
    ax_b, ax_c = fig.axes[1], fig.axes[2]
    np.testing.assert_allclose(offsets(by_gid(ax_b, "failing")), [[0.0, 2e-11]])
    np.testing.assert_allclose(offsets(by_gid(ax_c, "failing:absolute"))[:, 0], [2])
    only_relative = fn.verification_figure(t.isel(row=[0, 1, 3]))
    assert [x.get_text() for x in only_relative.axes[1].texts] == ["no row judged absolutely"]


# -- beyond --------------------------------------------------------------------------------------


def beyond() -> xr.Dataset:
    """One mode (σ = -0.5), two amplitudes; the larger lifts off at 0.2 s, sticks (lower nip) at 0.4 s, has a NaN last window."""
    gap = 1.3e-4
    t = np.array([0.1, 0.3, 0.5, 0.7])
    env = np.zeros((1, 2, 4, 2))
    env[0, 0] = np.outer(1.3e-7 * np.exp(-0.5 * t), [1.0, 0.5])
    env[0, 1] = [[1e-3, 2e-4], [8e-4, 1e-4], [3e-4, 7e-4], [np.nan, np.nan]]
    stick = np.full((1, 2, 2), np.nan)
    stick[0, 1, 1] = 0.4
    data = {
        "envelope": (("mode", "amplitude", "window", "dof"), env),
        "window_time": (("mode", "amplitude", "window"), np.array([[t, [0.1, 0.3, 0.5, np.nan]]])),
        "modal_amplitude": (("mode", "amplitude", "window"), np.array([[np.exp(-0.5 * t), [0.9, 0.6, 0.5, np.nan]]])),
        "contact_fraction": (("mode", "amplitude", "window"), np.array([[[1, 1, 1, 1], [1, 0.4, 0.3, np.nan]]], float)),
        "first_stick_time": (("mode", "amplitude", "roller"), stick),
        "first_lift_off_time": (("mode", "amplitude"), np.array([[np.nan, 0.2]])),
        "growth_rate_linear": (("mode",), np.array([-0.5])),
        "frequency_linear_hz": (("mode",), np.array([30.0])),
    }
    coords = {
        "mode": [2],
        "amplitude": np.array([1e-3, 10.0]) * gap,
        "amplitude_ratio": ("amplitude", [1e-3, 10.0]),
        "window": np.arange(4),
        "dof": ["x", "y"],
        "roller": ["upper", "lower"],
    }
    return xr.Dataset(data, coords=coords, attrs={"model": "two-roller", "case": "nominal", "lift_off_compression": gap})


def test_beyond_figure_plots_the_envelopes_events_and_linear_reference():
    ds = beyond()
    fig = fn.beyond_figure(ds)
    ax, ax_m, ax_c = fig.axes[:3]
    assert ax.get_yscale() == ax_m.get_yscale() == "log"
    # the envelope starts at A0 (t = 0), then max over the dofs per valid window
    t, y = xy(by_gid(ax, "envelope:1"))
    np.testing.assert_allclose(t, [0.0, 0.1, 0.3, 0.5])
    np.testing.assert_allclose(y, [1.3e-3, 1e-3, 8e-4, 7e-4])
    t0, y0 = xy(by_gid(ax, "envelope:0"))
    np.testing.assert_allclose(y0[1:], 1.3e-7 * np.exp(-0.5 * t0[1:]))
    # linear reference: slope σ on the log scale, from A0
    tl, yl = xy(by_gid(ax, "linear:1"))
    np.testing.assert_allclose(np.diff(np.log(yl)) / np.diff(tl), -0.5)
    assert yl[0] == pytest.approx(1.3e-3)
    # events on the curve at their times; none for the run without events
    tx, yx = xy(by_gid(ax, "lift_off:1"))
    assert tx[0] == 0.2 and yx[0] == pytest.approx(np.interp(0.2, t, y))
    ts, _ = xy(by_gid(ax, "stick:lower:1"))
    assert ts[0] == 0.4
    gids = {a.get_gid() for a in ax.lines}
    assert "lift_off:0" not in gids and "stick:upper:1" not in gids
    assert xy(by_gid(ax, "compression"))[1][0] == 1.3e-4
    # modal amplitude from 1, with exp(σ t); contact fraction per window
    tm, m = xy(by_gid(ax_m, "modal:1"))
    np.testing.assert_allclose(tm, [0.0, 0.1, 0.3, 0.5])
    np.testing.assert_allclose(m, [1.0, 0.9, 0.6, 0.5])
    tg, g = xy(by_gid(ax_m, "linear:modal"))
    np.testing.assert_allclose(g, np.exp(-0.5 * tg))
    np.testing.assert_allclose(xy(by_gid(ax_c, "contact:1"))[1], [1.0, 0.4, 0.3])
    assert "30.00 Hz" in ax.get_title() and "[m]" in ax.get_ylabel()
    assert png(fig)[:4] == b"\x89PNG"


# -- scans ----------------------------------------------------------------------------------------


def scan(model: str, slips: bool = True) -> xr.Dataset:
    n = 6
    data = {
        "omega1": ("sample", np.array([100.0, 110.0, 300.0, 50.0, 100.0, 120.0]), {"units": "rad/s"}),
        "omega2": ("sample", np.full(n, 100.0), {"units": "rad/s"}),
        "kby": ("sample", np.logspace(9, 12, n), {"units": "N/m^2"}),
        "flutter": ("sample", np.array([1, 1, 0, 0, 0, 1], np.int8)),
        "divergence": ("sample", np.array([0, 1, 1, 0, 0, 0], np.int8)),
        "marginal": ("sample", np.array([0, 0, 0, 1, 0, 0], np.int8)),
    }
    if slips:
        data["slip1"] = ("sample", np.array([0.01, -0.02, 0.01, 0.01, -0.01, 0.03]), {"units": "1"})
        data["slip2"] = ("sample", np.array([0.02, -0.01, -0.01, -0.02, 0.01, 0.01]), {"units": "1"})
    return xr.Dataset(data, attrs={"model": model, "seed": 4, "box": json.dumps({})})


def test_scan_figure_places_each_class_at_its_samples():
    a, b = scan("two-roller"), scan("single-slip", slips=False)
    fig = fn.scan_figure([a, b])
    assert len(fig.axes) == 3  # two panels for the slip model, one without slips
    ax, ax_s, ax_b = fig.axes
    ratio = a.omega1.values / a.omega2.values
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:flutter")), np.c_[ratio, a.kby.values][[0, 5]])
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:flutter and divergence")), [[1.1, a.kby.values[1]]])
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:divergence")), [[3.0, a.kby.values[2]]])
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:stable")), [[1.0, a.kby.values[4]]])
    assert to_hex(by_gid(ax, "scan:flutter").get_facecolor()[0]) == fn.CLASS_COLORS["flutter"]
    assert ax.get_xscale() == ax.get_yscale() == "log" and "[N/m^2]" in ax.get_ylabel()
    np.testing.assert_allclose(offsets(by_gid(ax_s, "scan:flutter")), np.c_[a.slip1.values, a.slip2.values][[0, 5]])
    assert ax_s.get_xscale() == ax_s.get_yscale() == "symlog"
    assert "flutter in 3 of 3 same-sign samples" in ax_s.get_title() and "0 of 3 opposite-sign" in ax_s.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["stable (1)", "marginal (1)", "divergence (1)", "flutter (2)", "flutter and divergence (1)"]
    assert "single-slip" in ax_b.get_title()
    with pytest.raises(ValueError, match="at least one"):
        fn.scan_figure([])


def test_model_colors_are_fixed_for_known_models_and_distinct_for_others():
    assert fn.model_color("two-roller") == fn.MODEL_COLORS["two-roller"]
    order = ["two-roller", "custom-a", "custom-b"]
    assert fn.model_color("custom-a", order) != fn.model_color("custom-b", order)


def test_tolerances_come_from_the_table_and_a_missing_one_is_named():
    t = table()
    t.attrs["growth_rate_tolerance"] = 1e-2
    ax_c = fn.verification_figure(t).axes[2]
    assert xy(by_gid(ax_c, "tolerance:growth_rate"))[1][0] == 1e-2
    del t.attrs["frequency_tolerance"]
    with pytest.raises(DatasetFormatError, match="frequency_tolerance"):
        fn.verification_figure(t)


def test_panels_draw_alone_and_the_slip_plane_has_its_zero_lines():
    ds = beyond()
    ax = Figure().add_subplot()
    panels_nonlinear.contact_panel(ax, ds, 2)
    np.testing.assert_allclose(xy(by_gid(ax, "contact:1")), [[0.1, 0.3, 0.5], [1.0, 0.4, 0.3]])
    assert ax.get_xlim()[1] == pytest.approx(1.015 * 0.7)  # the last valid window of any amplitude
    a = scan("two-roller")
    ax_s = Figure().add_subplot()
    panels_nonlinear.scan_slip_panel(ax_s, a)
    assert np.allclose(by_gid(ax_s, "zero:slip1").get_xdata(), 0.0)
    assert np.allclose(by_gid(ax_s, "zero:slip2").get_ydata(), 0.0)
    assert by_gid(ax_s, "zero:slip1").get_linestyle() == style.ZERO_LINE["ls"]
    assert ax_s.get_xlabel().endswith("[1]") and "slip1" in ax_s.get_xlabel()


def test_scan_figure_separates_unstable_samples_inside_and_outside_the_valid_domain():
    a = scan("two-roller")
    valid = np.array([1, 0, 0, 1, 0, 0], np.int8)  # flutter samples 0 (valid) and 5 (invalid); 1 and 2 invalid
    a["valid"] = ("sample", valid, {"units": "1"})
    a["damping_only_unstable"] = ("sample", np.array([0, 1, 0, 0, 0, 1], np.int8), {"units": "1"})
    fig = fn.scan_figure([a])
    ax, ax_s = fig.axes
    ratio = a.omega1.values / a.omega2.values
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:flutter")), [[ratio[0], a.kby.values[0]]])
    hollow = by_gid(ax, "scan:flutter:invalid")
    np.testing.assert_allclose(offsets(hollow), [[ratio[5], a.kby.values[5]]])
    assert len(hollow.get_facecolor()) == 0 or hollow.get_facecolor()[0][3] == 0  # not filled
    assert to_hex(hollow.get_edgecolor()[0]) == fn.CLASS_COLORS["flutter"]
    np.testing.assert_allclose(offsets(by_gid(ax, "scan:divergence:invalid")), [[3.0, a.kby.values[2]]])
    assert [g for g in (c.get_gid() for c in ax.collections) if g == "scan:divergence"] == []
    # every unstable sample drawn exactly once; the stable ones as before
    drawn = sum(len(c.get_offsets()) for c in ax.collections if str(c.get_gid()).startswith("scan:"))
    assert drawn == a.sizes["sample"]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "flutter, premises hold (1)" in labels and "flutter, a premise fails (1)" in labels
    assert "1 of 3 flutter samples where every premise holds" in ax_s.get_title()  # sample 1: flutter and divergence
    np.testing.assert_allclose(offsets(by_gid(ax_s, "scan:flutter:invalid")), [[a.slip1.values[5], a.slip2.values[5]]])
    # the scan's flags are not taken for parameters in the fallback panel
    b = scan("single-slip", slips=False).drop_vars(["omega1"])
    b["valid"] = ("sample", valid, {"units": "1"})
    b["damping_only_unstable"] = ("sample", valid, {"units": "1"})
    b["m2"] = ("sample", np.linspace(100.0, 200.0, 6), {"units": "kg"})  # after the flags
    ax_b = fn.scan_figure([b]).axes[0]
    assert {ax_b.get_xlabel(), ax_b.get_ylabel()} == {"kby [N/m^2]", "m2 [kg]"}
