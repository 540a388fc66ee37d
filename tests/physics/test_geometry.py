"""Geometric identities of the nip (property-based over radii, thicknesses, displacements)."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from calstudy.physics.geometry import cap_depth, single_nip, thickness_single, thickness_two_roller, two_roller_nip

radius = st.floats(0.05, 2.0)
h0s = st.floats(5e-6, 100e-6)
extra = st.floats(10e-6, 400e-6)  # h1 - h0
disp = st.floats(-30e-6, 30e-6)
xdisp = st.floats(-2e-3, 2e-3)


@given(r=radius, s_frac=st.floats(0.0, 0.2))
def test_cap_depth_equals_naive_form(r: float, s_frac: float) -> None:
    s = s_frac * r
    naive = r - math.sqrt(r * r - s * s)
    assert math.isclose(float(cap_depth(r, s)), naive, rel_tol=1e-9, abs_tol=1e-15)


@given(r=radius, h0=h0s, dh=extra, y=disp)
def test_single_nip_entry_has_entering_thickness(r: float, h0: float, dh: float, y: float) -> None:
    h1 = h0 + dh
    nip = single_nip(r, h0, h1, y)
    assert nip.in_contact == (h0 + y < h1)
    if nip.in_contact:
        assert math.isclose(float(thickness_single(r, nip.h_min, nip.s_hat)), h1, rel_tol=1e-12)
        # Eq. (4): cos(alpha_hat) = 1 - (h1 - h0 - y)/r
        cos_hat = math.sqrt(1 - (float(nip.s_hat) / r) ** 2)
        assert math.isclose(1 - cos_hat, (h1 - h0 - y) / r, rel_tol=1e-9)


@given(r1=radius, r2=radius, h0=h0s, dh=extra, x1=xdisp, y1=disp, x2=xdisp, y2=disp)
def test_two_roller_nip_identities(r1, r2, h0, dh, x1, y1, x2, y2) -> None:
    h1 = h0 + dh
    nip = two_roller_nip(r1, r2, h0, h1, x1, y1, x2, y2)
    # Eq. (12): (x2 - x1)² + (r1 + r2 + h0 + y1 + y2)² = (r1 + r2 + h_min)²
    lhs = (x2 - x1) ** 2 + (r1 + r2 + h0 + y1 + y2) ** 2
    assert math.isclose(lhs, (r1 + r2 + float(nip.h_min)) ** 2, rel_tol=1e-14)
    assert math.isclose(float(nip.sin_alpha0) ** 2 + float(nip.cos_alpha0) ** 2, 1.0, rel_tol=1e-14)
    # the chosen sign: sin(alpha0) = (x2 - x1)/D, tan(alpha0) = (x2 - x1)/(r1 + r2 + h0 + y1 + y2)
    assert math.isclose(float(nip.sin_alpha0), (x2 - x1) / float(nip.distance), rel_tol=1e-12, abs_tol=1e-300)
    tan_a0 = float(nip.sin_alpha0 / nip.cos_alpha0)
    assert math.isclose(tan_a0, (x2 - x1) / (r1 + r2 + h0 + y1 + y2), rel_tol=1e-12, abs_tol=1e-300)
    if nip.in_contact:
        assert math.isclose(float(thickness_two_roller(r1, r2, nip.h_min, nip.s_hat)), h1, rel_tol=1e-10)


@given(r1=radius, r2=radius, h0=h0s, x1=xdisp, y1=disp, x2=xdisp, y2=disp)
def test_narrowest_point_lies_on_line_of_centres(r1, r2, h0, x1, y1, x2, y2) -> None:
    """Eqs. (16), (18c), (21): s = 0 at alpha1 = -alpha0 on roller 1 and alpha2 = +alpha0 on roller 2."""
    nip = two_roller_nip(r1, r2, h0, h0 + 1e-4, x1, y1, x2, y2)
    a0 = math.atan2(float(nip.sin_alpha0), float(nip.cos_alpha0))
    c1 = np.array([x1, r1 + r2 + h0 + y1])  # roller 2 centre at (x2, -y2) with y2 downward
    c2 = np.array([x2, -y2])
    n = (c1 - c2) / np.linalg.norm(c1 - c2)
    a1 = -a0
    p1 = c1 + r1 * np.array([-math.sin(a1), -math.cos(a1)])  # Eq. (17a)'s surface point
    a2 = a0
    p2 = c2 + r2 * np.array([-math.sin(a2), math.cos(a2)])  # Eq. (17b)'s surface point
    np.testing.assert_allclose(p1, c1 - r1 * n, atol=1e-13)
    np.testing.assert_allclose(p2, c2 + r2 * n, atol=1e-13)
    # signed gap between these points along the line of centres = h_min
    assert math.isclose(float((p1 - p2) @ n), float(nip.h_min), rel_tol=1e-6, abs_tol=1e-12)


@given(r1=radius, r2=radius, h0=h0s, x1=xdisp, y1=disp, x2=xdisp, y2=disp, s_frac=st.floats(0.0, 1.0))
def test_corrected_eq15_equals_eq14(r1, r2, h0, x1, y1, x2, y2, s_frac) -> None:
    """h = h_min + r1 (1 - cos(alpha1 + alpha0)) + r2 (1 - cos(alpha2 - alpha0)) with Eq. (16)."""
    nip = two_roller_nip(r1, r2, h0, h0 + 1e-4, x1, y1, x2, y2)
    a0 = math.atan2(float(nip.sin_alpha0), float(nip.cos_alpha0))
    s = s_frac * 0.01 * min(r1, r2)
    a1 = math.asin(s / r1) - a0  # Eq. (16a): s = r1 sin(alpha1 + alpha0)
    a2 = math.asin(s / r2) + a0  # Eq. (16b): s = r2 sin(alpha2 - alpha0)
    eq15 = float(nip.h_min) + r1 * (1 - math.cos(a1 + a0)) + r2 * (1 - math.cos(a2 - a0))
    eq14 = float(thickness_two_roller(r1, r2, nip.h_min, s))
    assert math.isclose(eq15, eq14, rel_tol=1e-6, abs_tol=1e-15)
    # the printed Eq. (15) (signs of alpha0 swapped) does not give h_min at s = 0 when tilted
    if abs(a0) > 1e-4:
        a1_0, a2_0 = -a0, a0
        printed = float(nip.h_min) + r1 * (1 - math.cos(a1_0 - a0)) + r2 * (1 - math.cos(a2_0 + a0))
        assert printed - float(nip.h_min) > 1e-9


@given(r1=radius, r2=radius, h0=h0s, dh=extra, x1=xdisp, y1=disp, x2=xdisp, y2=disp)
def test_swapping_rollers_mirrors_the_nip(r1, r2, h0, dh, x1, y1, x2, y2) -> None:
    a = two_roller_nip(r1, r2, h0, h0 + dh, x1, y1, x2, y2)
    b = two_roller_nip(r2, r1, h0, h0 + dh, x2, y2, x1, y1)
    assert math.isclose(float(a.h_min), float(b.h_min), rel_tol=1e-13)
    assert math.isclose(float(a.s_hat), float(b.s_hat), rel_tol=1e-9, abs_tol=1e-15)
    assert math.isclose(float(a.sin_alpha0), -float(b.sin_alpha0), rel_tol=1e-13, abs_tol=1e-300)
