"""Eigenvalue sensitivities: finite differences and Euler's homogeneity identity."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.studies.mechanism import coupling_contributions, eigenvalue_derivatives, parameter_sensitivities


@pytest.mark.parametrize("name", ["two-roller", "two-roller-stick", "single-slip"])
def test_euler_identity_of_contributions(name: str) -> None:
    """λ(M, βD, β²S) = βλ  ⇒  λ = Σ c^D + 2 Σ c^S."""
    model = get_model(name)
    p = model.parameters({"dx": 300.0, "dy": 100.0} if name == "single-slip" else {})
    ds = coupling_contributions(model, p)
    total_re = ds["damping_contribution_real"].sum(("dof", "dof_col")) + 2 * ds["stiffness_contribution_real"].sum(
        ("dof", "dof_col")
    )
    total_im = ds["damping_contribution_imag"].sum(("dof", "dof_col")) + 2 * ds["stiffness_contribution_imag"].sum(
        ("dof", "dof_col")
    )
    np.testing.assert_allclose(total_re, ds["growth_rate"], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(total_im, 2 * np.pi * ds["frequency"], rtol=1e-9)


def test_derivatives_match_finite_differences_of_single_entries() -> None:
    model = get_model("two-roller")
    system = linearize(model, model.parameters())
    eig = eigenanalysis(system)
    d_stiff, d_damp = eigenvalue_derivatives(eig)
    n = 4
    base = eig.eigenvalues[:n]
    for i, j in [(0, 1), (1, 0), (2, 3), (3, 3)]:
        h = 1e-7 * np.abs(system.stiffness).max()
        s = system.stiffness.copy()
        s[i, j] += h
        sym = 0.5 * (s + s.T)
        pert = eigenanalysis(dataclasses.replace(system, K=sym, N=s - sym)).eigenvalues[:n]
        np.testing.assert_allclose((pert - base) / h, d_stiff[:, i, j], rtol=1e-3, atol=1e-4 * np.abs(d_stiff).max())
        dh = 1.0
        dmat = system.D.copy()
        dmat[i, j] += dh
        pert = eigenanalysis(dataclasses.replace(system, D=dmat)).eigenvalues[:n]
        np.testing.assert_allclose((pert - base) / dh, d_damp[:, i, j], rtol=1e-3, atol=1e-4 * np.abs(d_damp).max())


def test_parameter_sensitivity_of_an_uncoupled_damped_mode() -> None:
    """Single-slip x-mode: σ = -dx/(2m)  ⇒  dx ∂σ/∂dx = σ and m ∂σ/∂m = -σ."""
    model = get_model("single-slip")
    p = model.parameters(dx=500.0, dy=0.0)
    ds = parameter_sensitivities(model, p)
    x_mode = int(np.argmin(np.abs(ds["frequency"].values - 17.3)))
    sigma = float(ds["growth_rate"][x_mode])
    assert float(ds["growth_rate_elasticity"].sel(parameter="dx")[x_mode]) == pytest.approx(sigma, rel=1e-6)
    assert float(ds["growth_rate_elasticity"].sel(parameter="m")[x_mode]) == pytest.approx(-sigma, rel=1e-3)
    assert np.isnan(ds["growth_rate_elasticity"].sel(parameter="dy")).all()  # zero value: not perturbed


def test_scan_classifies_flutter_and_divergence_consistently() -> None:
    """Flutter rows have a growing complex pair, divergence rows a growing real eigenvalue."""
    from calstudy.studies.scan import random_stability_scan

    ds = random_stability_scan("two-roller-stick", samples=400, seed=5)
    model = get_model("two-roller-stick")
    keys = [k for k in ds.data_vars if k in {s.key for s in model.specs}]
    for flag in ("flutter", "divergence"):
        rows = np.nonzero(ds[flag].values)[0][:3]
        for i in rows:
            p = model.parameters({k: float(ds[k][i]) for k in keys})  # the sampled dampings included (issue 10)
            lam = eigenanalysis(linearize(model, p)).eigenvalues
            growing = lam[lam.real > 1e-6]
            assert len(growing) > 0
            if flag == "flutter":
                assert np.any(growing.imag != 0)
            else:
                assert np.any(growing.imag == 0)
    assert ds.attrs["flutter_count"] == int(ds["flutter"].sum())
