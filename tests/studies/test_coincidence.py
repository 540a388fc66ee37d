"""Coincident frequencies, Jordan blocks and secular growth (calstudy.studies.coincidence; Sec. 2 after Eq. (11)).

Independent routes: the root found on the production linearisation against the closed forms of
Eqs. (8)-(11) and (29)-(30); the Jordan block's known exponents (Lidskii: a 2x2 block splits like
ε^(1/2)); the secular slope of the nonlinear run against the matrix exponential of the linear system
and against the Jordan-chain formula; halving the amplitude halves their difference (a nonlinear effect).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.data.schema import check_dataset
from calstudy.physics import closed_forms
from calstudy.physics.models import get_model
from calstudy.studies.coincidence import (
    coincidence_dataset,
    envelope,
    jordan_chain_slope,
    jordan_study,
    locate_coincidence,
    perturbed_system,
    secular_growth,
)

CASES = [
    ("single-slip", {"slip": -0.01}),  # driven by the paper over the whole nip: Eq. (11), lower sign
    ("single-slip", {"slip": 0.01}),  # drives the paper: upper sign
    ("single-slip", {"slip": 1e-4}),  # a sticking point in the nip: Eq. (8)
    ("single-stick", {}),  # Eq. (29)
]


def _closed_form(model: str, p):
    return (closed_forms.single_slip_matrices if model == "single-slip" else closed_forms.single_stick_matrices)(p)


@pytest.mark.parametrize(("name", "overrides"), CASES)
def test_root_agrees_with_the_closed_forms(name, overrides):
    model = get_model(name)
    p = model.parameters(overrides)
    c = locate_coincidence(model, p)
    _, d, k = _closed_form(name, model.parameters({**overrides, "kx": c.kx}))
    # coincidence k_x = k_y + k_by r sin α̂0 (the yy entry of (8), (10), (29))
    assert abs(c.kx - k[1, 1]) <= 1e-8 * k[1, 1]
    assert c.coupling == pytest.approx(k[0, 1], rel=1e-6)
    assert abs(c.lower_coupling) <= 1e-9 * abs(k[0, 1])  # one-sided coupling
    assert c.nip_damping == pytest.approx(d[0, 0], rel=1e-6, abs=1e-6)  # f_d of Eq. (8), zero without sticking point
    assert c.jordan_block == (d[0, 0] == 0.0)
    assert abs(c.discriminant) <= 1e-9 * c.frequency_rad_s**4


def test_jordan_block_exponents_and_rank():
    model = get_model("single-slip")
    p = model.parameters(slip=-0.01)
    c = locate_coincidence(model, p)
    det = np.logspace(-7, -3, 5)
    eps = np.logspace(-10, -4, 4)
    j = jordan_study(model, p, c, det, eps)
    # structured detuning: S stays triangular, the eigenvalues split linearly, κ ~ |S_xy|/(k_x* δ)
    assert j["condition_exponent"] == pytest.approx(-1.0, abs=0.02)
    assert j["separation_exponent"] == pytest.approx(1.0, abs=0.01)
    assert j["angle_exponent"] == pytest.approx(1.0, abs=0.05)
    assert np.all(np.diff(j["condition_number"]) < 0) and np.all(np.diff(j["eigenvector_angle"]) > 0)
    # a generic coupling splits the 2x2 Jordan block like ε^(1/2)
    assert j["perturbed_condition_exponent"] == pytest.approx(-0.5, abs=0.01)
    assert j["perturbed_growth_exponent"] == pytest.approx(0.5, abs=0.01)
    np.testing.assert_allclose(j["perturbed_growth_rate"], j["perturbed_growth_first_order"], rtol=1e-3)
    # one eigenvector for the double root: rank of P(λ*) is n - 1
    assert j["pencil_rank"] == 1
    assert min(j["pencil_singular_values"]) < 1e-8 < max(j["pencil_singular_values"])


def test_the_opposite_coupling_sign_splits_the_frequencies_and_stays_stable():
    model = get_model("single-slip")
    c = locate_coincidence(model, model.parameters(slip=-0.01))
    from calstudy.numerics.eigen import eigenanalysis

    lam = eigenanalysis(perturbed_system(c.system, 1e-6 * c.coupling)).eigenvalues
    assert np.max(np.abs(lam.real)) <= 1e-9 * np.max(np.abs(lam))
    split = np.ptp(np.sort(lam.imag[lam.imag > 0]))
    # ω² = ω*² ± √(ε) |S_xy|/m
    assert split == pytest.approx(math.sqrt(1e-6) * abs(c.coupling) / (float(c.system.M[0, 0]) * c.frequency_rad_s), rel=1e-3)


def test_sticking_point_damping_removes_the_jordan_block():
    model = get_model("single-slip")
    p = model.parameters(slip=1e-4)
    c = locate_coincidence(model, p)
    assert not c.jordan_block and c.nip_damping > 0
    j = jordan_study(model, p, c, np.logspace(-7, -3, 5), np.logspace(-10, -4, 4))
    assert np.ptp(j["condition_number"]) <= 1e-6 * np.min(j["condition_number"])  # bounded: no growth as δ → 0
    assert abs(j["condition_exponent"]) < 1e-3
    assert j["root_separation"] > 0.1 * c.frequency_rad_s
    assert j["perturbed_growth_exponent"] == pytest.approx(1.0, abs=0.01)  # regular perturbation, no √ε


def test_secular_growth_matches_the_linear_prediction():
    model = get_model("single-slip")
    p = model.parameters(slip=-0.01)
    c = locate_coincidence(model, p)
    amp = 1e-3 * float(p.h1 - p.h0)
    s = secular_growth(model, c, amplitude=amp, periods=20)
    assert s["slope_linear"] == pytest.approx(jordan_chain_slope(c, amp), rel=1e-9)  # matrix exponential vs Jordan chain
    err = (s["slope_nonlinear"] - s["slope_linear"]) / s["slope_linear"]
    assert abs(err) < 1e-3
    half = secular_growth(model, c, amplitude=0.5 * amp, periods=20)
    err_half = (half["slope_nonlinear"] - half["slope_linear"]) / half["slope_linear"]
    assert err_half / err == pytest.approx(0.5, abs=0.1)  # the difference is the nonlinearity, linear in the amplitude
    # the envelope grows linearly: its windowed values lie on the fitted line
    tc, env = envelope(s["time"], s["x_nonlinear"], c.frequency_rad_s)
    np.testing.assert_allclose(env[2:], s["slope_nonlinear"] * tc[2:], rtol=0.05)


def test_dataset_summary_and_figures():
    from calstudy.presentation.figures_coincidence import condition_figure, secular_figure
    from calstudy.text.coincidence import coincidence_summary

    model = get_model("single-slip")
    ds = coincidence_dataset(
        model,
        {"driven": {"slip": -0.01}, "sticking_point": {"slip": 1e-4}},
        detunings=np.logspace(-7, -3, 3),
        perturbations=np.logspace(-10, -4, 3),
        amplitude_ratio=1e-3,
        periods=6,
    )
    check_dataset(ds)
    assert list(ds["jordan_block"].values) == [1, 0]
    assert np.isnan(ds["secular_slope_relative_error"].values[1]) and np.isfinite(ds["secular_slope_relative_error"].values[0])
    # the quasi-stationary premise at f*, from the closed-form nip length s_hat = r sin α̂0 (transit time s_hat/v)
    p = model.parameters(slip=-0.01)
    s_hat = p.r * math.sin(closed_forms.nip_entry_angle(p.r, p.h0, p.h1))
    f_star = float(ds["coincidence_frequency_hz"].values[0])
    expected = 1.0 / (f_star * p.quasi_stationary_ratio * s_hat / p.v) - 1.0
    iq = list(ds["premise"].values).index("quasi_stationary_nip")
    assert float(ds["premise_margin"].values[0, iq]) == pytest.approx(expected, rel=1e-9)
    assert list(ds["valid"].values) == [int(np.all(ds["premise_margin"].values[i] > 0)) for i in range(2)]
    text = coincidence_summary([ds])
    assert text.count("\n| `single-slip` |") == 4  # two cases in the coincidence table, two in the secular table
    assert format(float(ds["stiffness_ratio"].values[0]), ".4g") in text
    fig = condition_figure([ds])
    gids = {line.get_gid() for ax in fig.axes for line in ax.lines}
    assert {"kappa_detuning:single-slip:driven", "sigma_first_order:single-slip:driven"} <= gids
    assert "sigma_first_order:single-slip:sticking_point" not in gids
    (line,) = [ln for ln in fig.axes[0].lines if ln.get_gid() == "kappa_detuning:single-slip:driven"]
    np.testing.assert_allclose(line.get_ydata(), ds["condition_number"].values[0])
    fig2 = secular_figure([ds])
    assert any(ln.get_gid() == "jordan:single-slip:driven" for ax in fig2.axes for ln in ax.lines)


def test_bad_input_is_refused_by_name():
    with pytest.raises(ValueError, match="two-roller"):
        locate_coincidence(get_model("two-roller"), get_model("two-roller").parameters())
    from calstudy.pipeline.settings import coincidence

    with pytest.raises(KeyError, match="two-roller"):
        coincidence({"coincidence": {"models": {"single-slip": {}}}, "models": {}}, "two-roller")
    model = get_model("single-stick")
    with pytest.raises(ValueError, match="amplitude_ratio"):
        coincidence_dataset(model, {"s": {}}, detunings=[1e-3], perturbations=[1e-6], amplitude_ratio=0.0, periods=4)
