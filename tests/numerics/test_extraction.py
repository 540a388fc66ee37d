"""The modal extractor on signals with known growth rate and frequency."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.numerics.modal_fit import extract_mode, fit_line, fit_modal_signal, modal_coordinate
from calstudy.physics.models import get_model
from calstudy.studies.simulation import trajectory_dataset


def _signal(sigma: float, f: float, periods: float = 12.0, per_period: int = 20) -> tuple[np.ndarray, np.ndarray]:
    t = np.arange(int(periods * per_period) + 1) / (per_period * f)
    return t, 3e-8 * np.exp((sigma + 2j * math.pi * f) * t + 0.3j)


@given(sigma=st.floats(-0.5, 0.5), f=st.floats(5.0, 300.0))
def test_clean_exponential_is_recovered_exactly(sigma: float, f: float) -> None:
    t, eta = _signal(sigma, f)
    fit = fit_modal_signal(t, eta)
    assert fit.growth_rate == pytest.approx(sigma, abs=1e-9 * f)
    assert fit.frequency_hz == pytest.approx(f, rel=1e-11)
    assert fit.periods == 12
    assert fit.growth_rate_uncertainty < 1e-9 * f


def test_second_mode_drops_out_of_the_projection() -> None:
    """A linear two-roller motion in modes 2 and 3 (mode 3 ten times larger): mode 2's λ is recovered to 1e-10."""
    model = get_model("two-roller")
    p = model.parameters()
    eig = eigenanalysis(linearize(model, p))
    lam, x = eig.eigenvalues, eig.right
    t = np.arange(400) * 1.6e-3
    z = np.real(1e-8 * np.exp(lam[2] * t)[:, None] * x[:, 2] + 1e-7 * np.exp(lam[3] * t + 1.0j)[:, None] * x[:, 3])
    n = len(model.dofs)
    eta = modal_coordinate(eig, 2, z[:, :n], z[:, n:])
    fit = fit_modal_signal(t, eta)
    assert fit.growth_rate == pytest.approx(lam[2].real, rel=1e-9)
    assert fit.angular_frequency == pytest.approx(lam[2].imag, rel=1e-12)
    # the same through a trajectory dataset
    ds = trajectory_dataset(model, p, t, z, case="synthetic", mode=2, amplitude=1e-8, time_step=1.6e-3)
    fit_ds = extract_mode(ds, eig, 2)
    assert fit_ds.growth_rate == pytest.approx(fit.growth_rate, rel=1e-12)
    # without the projection (the analytic signal of x2, mode 2's main coordinate) mode 3 spoils the fit
    raw = fit_modal_signal(t, z[:, 2] + 1j * z[:, n + 2] / lam[2].imag)
    assert abs(raw.growth_rate - lam[2].real) > 1e3 * abs(fit.growth_rate - lam[2].real)


def _contaminated(sigma: float, f: float, eps: float, periods: float = 12.0) -> tuple[np.ndarray, np.ndarray]:
    """What quadratic nonlinear terms leave: components at 0 and 2ω whose size follows |η|²."""
    t, eta = _signal(sigma, f, periods)
    w = 2 * math.pi * f
    rel = eps * np.exp(sigma * t) * (0.7 * np.exp(-1j * w * t + 0.4j) + 0.5 * np.exp(1j * w * t + 1.1j))
    return t, eta * (1.0 + rel)


@pytest.mark.parametrize(("sigma", "f"), [(-0.0124, 30.58), (-0.0256, 185.2), (0.004, 17.2)])
def test_nonlinear_ripple_is_removed_and_covered(sigma: float, f: float) -> None:
    """A 1e-4 ripple: the harmonic fit recovers σ to < 1e-4 of itself; the plain line fit's error lies within its uncertainty."""
    t, eta = _contaminated(sigma, f, 1e-4)
    fit = fit_modal_signal(t, eta)
    assert abs(fit.growth_rate - sigma) < 1e-4 * abs(sigma)
    assert abs(fit.growth_rate - sigma) <= 3 * fit.growth_rate_uncertainty + 1e-12
    assert fit.frequency_hz == pytest.approx(f, rel=1e-7)
    line = fit_modal_signal(t, eta, harmonics=0)
    assert abs(line.growth_rate - sigma) > 10 * abs(fit.growth_rate - sigma)  # the ripple leaks into the line fit
    assert abs(line.growth_rate - sigma) <= line.growth_rate_uncertainty


def test_uncertainty_covers_round_off_like_noise() -> None:
    """White and random-walk noise on log|η| (the latter is integrated round-off): |error| <= 3u in >= 95 % of cases."""
    rng = np.random.default_rng(11)
    sigma, f = -0.0124, 30.58
    t, eta = _signal(sigma, f, periods=12)
    ratios = []
    for k in range(60):
        if k % 2:
            noise = 1e-9 * np.cumsum(rng.normal(size=t.size))  # random walk
        else:
            noise = 1e-8 * rng.normal(size=t.size)  # white
        fit = fit_modal_signal(t, eta * np.exp(noise + 1j * noise))
        ratios.append(abs(fit.growth_rate - sigma) / fit.growth_rate_uncertainty)
    ratios = np.array(ratios)
    assert np.mean(ratios <= 3.0) >= 0.95
    assert np.median(ratios) > 0.05  # and not absurdly conservative


def test_random_walk_slope_error_formula() -> None:
    """var(slope of a random walk) = 6 g/(5 T Δt): the walk part of the standard error against an ensemble."""
    rng = np.random.default_rng(2)
    t = np.linspace(0.0, 1.0, 500)
    slopes, ses = [], []
    for _ in range(400):
        fit = fit_line(t, np.cumsum(rng.normal(size=t.size)))
        slopes.append(fit.slope)
        ses.append(fit.slope_se_walk)
    assert np.mean(ses) == pytest.approx(np.std(slopes), rel=0.15)


def test_halves_and_window() -> None:
    """A change of growth rate in mid-record shows in the halves and in the uncertainty."""
    f = 30.0
    t = np.arange(481) / (20 * f)
    sigma = np.where(t < t[-1] / 2, -0.1, 0.1)
    log_amp = np.cumsum(np.concatenate([[0.0], sigma[:-1] * np.diff(t)]))
    fit = fit_modal_signal(t, np.exp(log_amp + 2j * math.pi * f * t))
    first, second = fit.growth_rate_halves
    assert first == pytest.approx(-0.1, abs=5e-3) and second == pytest.approx(0.1, abs=5e-3)
    assert fit.growth_rate_uncertainty >= 0.09
    assert fit.t_end == pytest.approx(24 / f)


def test_refused_signals() -> None:
    t, eta = _signal(-0.01, 30.0, periods=1.5)
    with pytest.raises(ValueError, match="periods = 1"):
        fit_modal_signal(t, eta)
    t, eta = _signal(-0.01, 30.0, periods=12, per_period=5)
    with pytest.raises(ValueError, match="samples per period"):
        fit_modal_signal(t, eta)
    with pytest.raises(ValueError, match="nonzero"):
        fit_modal_signal(t, np.zeros_like(eta))
    with pytest.raises(ValueError, match="periods = 30"):
        fit_modal_signal(*_signal(-0.01, 30.0), periods=30)
