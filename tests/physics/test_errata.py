"""Tests that decide errata entries of docs/errata.md not covered elsewhere."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
import scipy.optimize

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.geometry import single_nip, two_roller_nip
from calstudy.physics.models import MODELS, PAPER_SPEED, get_model
from calstudy.physics.nip import bedding_line_load


def _two_roller_nip_length(r1: float, r2: float, h0: float, h1: float) -> float:
    """Eq. (14) at rest, solved independently of calstudy.physics.geometry: ``h(s_hat) = h1`` by Brent's method."""

    def gap(s: float) -> float:
        return h0 + r1 * (1 - math.sqrt(1 - (s / r1) ** 2)) + r2 * (1 - math.sqrt(1 - (s / r2) ** 2)) - h1

    return scipy.optimize.brentq(gap, 0.0, 0.5 * min(r1, r2), xtol=1e-18, rtol=1e-15)


@pytest.mark.parametrize("name", MODELS)
def test_paper_speed_is_800_m_per_min(name: str) -> None:
    """E1: every model's paper speed ``v`` is 800 m/min, stored in m/s (the code's default, not a literal here)."""
    model = get_model(name)
    (spec,) = [s for s in model.specs if s.key == "v"]
    assert spec.unit == "m/s"
    assert model.parameters().v == PAPER_SPEED == 800.0 / 60.0


def test_transit_times_per_period_are_the_ones_the_errata_quote() -> None:
    """E1's reasoning (docs/errata.md): nip 7.23 mm (6.70 mm); 61 (66) transit times per 30 Hz period, 9.2 (10.0) at 200 Hz.

    The nip lengths from the code's geometry agree with Eq. (14) solved independently (two rollers) and with the
    closed form ``r sin α̂``, ``cos α̂ = 1 - (h1 - h0)/r`` (one roller), to round-off; the ratios use the models' own ``v``.
    """
    two = get_model("two-roller").parameters()
    s2 = float(two_roller_nip(two.r1, two.r2, two.h0, two.h1, 0, 0, 0, 0).s_hat)
    assert s2 == pytest.approx(_two_roller_nip_length(two.r1, two.r2, two.h0, two.h1), rel=1e-12)
    one = get_model("single-slip").parameters()
    s1 = float(single_nip(one.r, one.h0, one.h1, 0.0).s_hat)
    assert s1 == pytest.approx(one.r * math.sin(math.acos(1 - (one.h1 - one.h0) / one.r)), rel=1e-12)
    assert (round(s2 * 1e3, 2), round(s1 * 1e3, 2)) == (7.23, 6.70)
    per_period = {f: ((1 / f) / (s2 / two.v), (1 / f) / (s1 / one.v)) for f in (30.0, 200.0)}
    assert [round(x) for x in per_period[30.0]] == [61, 66]  # "about seventy"
    assert [round(x, 1) for x in per_period[200.0]] == [9.2, 10.0]  # "over ten times", just about


def test_line_load_vanishes_at_entry() -> None:
    """E5: F_bn = k_by (h1 - h) is zero at the entry and largest at the narrowest point."""
    p = get_model("two-roller").parameters()
    nip = two_roller_nip(p.r1, p.r2, p.h0, p.h1, 0, 0, 0, 0)
    s = np.linspace(0.0, float(nip.s_hat), 101)
    load = bedding_line_load(p.kby, nip.compression, p.r1, p.r2, s[None, :])[0]
    assert load[-1] == pytest.approx(0.0, abs=1e-9 * load[0])
    assert load[0] == pytest.approx(p.kby * (p.h1 - p.h0), rel=1e-12)
    assert np.all(np.diff(load) < 0)


def test_kby_unit_gives_the_200_hz_pair() -> None:
    """E9: with k_by in N/m² the rollers' counter-phase mode is the 2-dof vertical oscillator coupled by ``k_by s_hat``.

    Independent route: masses, ``k1y``, ``k2y`` and the nip's normal stiffness ``k_by s_hat`` (``s_hat`` from Eq. (14)
    solved here) give the mode in closed form. The full model differs from it only by the one-sided x-y coupling of
    the nip (second order: ``|K_xy| |K_yx| / (m² ω_y² (ω_y² - ω_x²))``, ω_x the highest horizontal mode), and
    by the damping (first order in ζ² ≈ 5e-10). Read as N/m (``k_by`` the stiffness itself) the pair would lie above 2 kHz.
    """
    model = get_model("two-roller")
    p = model.parameters()
    system = linearize(model, p)
    eig = eigenanalysis(system)
    top = float(eig.frequency_hz[eig.representatives].max())

    def vertical_pair_hz(k_nip: float) -> float:
        stiffness = np.array([[p.k1y + k_nip, k_nip], [k_nip, p.k2y + k_nip]])
        w2 = scipy.linalg.eigvalsh(stiffness, np.diag([p.m1, p.m2]))
        return float(np.sqrt(w2.max()) / (2 * np.pi))

    s_hat = _two_roller_nip_length(p.r1, p.r2, p.h0, p.h1)
    expected = vertical_pair_hz(p.kby * s_hat)
    y = [system.dofs.index(d) for d in ("y1", "y2")]
    x = [system.dofs.index(d) for d in ("x1", "x2")]
    k = system.stiffness
    w_y2 = (2 * np.pi * expected) ** 2
    # ten times the largest uncoupled horizontal ω² (k2x/m2, the ~31 Hz mode): a margin for the coupling's shift of it
    w_x2 = 10 * max(p.k1x / p.m1, p.k2x / p.m2)
    coupling = np.abs(k[np.ix_(x, y)]).max() * np.abs(k[np.ix_(y, x)]).max() / (min(p.m1, p.m2) ** 2 * w_y2 * (w_y2 - w_x2))
    assert coupling < 1e-4
    assert top == pytest.approx(expected, rel=2 * coupling)
    assert abs(top - expected) > 0  # the coupling is there; the bound is not vacuous
    assert vertical_pair_hz(p.kby) > 2000.0
