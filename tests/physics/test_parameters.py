"""Parameter validation: every refusal names the key and the value."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from calstudy.physics.models import MODELS, PAPER_SPEED, get_model
from calstudy.physics.parameters import ParameterError


@pytest.mark.parametrize("name", list(MODELS))
def test_defaults_resolve_and_stiffness_follows_mass(name: str) -> None:
    model = get_model(name)
    p = model.parameters()
    m_key = "m" if "m" in p else "m1"
    k_key = "kx" if "kx" in p else "k1x"
    w_key = "omega" if "omega" in p else "omega1"
    assert p[k_key] == pytest.approx(p[m_key] * p[w_key] ** 2, rel=1e-15)
    heavier = model.parameters({m_key: 2 * p[m_key]})
    assert heavier[k_key] == pytest.approx(2 * p[k_key], rel=1e-15)
    # an explicit stiffness wins over the derived default
    assert model.parameters({m_key: 2 * p[m_key], k_key: 5.0})[k_key] == 5.0


def test_table1_values() -> None:
    p = get_model("two-roller").parameters()
    assert p.m1 == 6447 and p.m2 == 16114 and p.r1 == 0.345 and p.r2 == 0.483
    assert p.h1 == 150e-6 and p.h0 == 20e-6 and p.mu == 0.5 and p.kby == 8.5e11
    assert p.v == pytest.approx(800 / 60) and p.d1x == p.d2y == 400
    assert p.omega2 == pytest.approx(2 * math.pi * 30.6)


def test_single_roller_half_thickness_convention() -> None:
    p = get_model("single-slip").parameters()
    full = get_model("two-roller").parameters()
    assert p.h1 == full.h1 / 2 and p.h0 == full.h0 / 2 and p.kby == 2 * full.kby
    assert p.m == full.m1 and p.r == full.r1 and p.v == PAPER_SPEED


@pytest.mark.parametrize(
    ("name", "key", "value"),
    [
        ("two-roller", "m1", 0.0),
        ("two-roller", "m2", -3.0),
        ("two-roller", "r1", 0.0),
        ("two-roller", "k2y", -1.0),
        ("two-roller", "kby", 0.0),
        ("two-roller", "v", 0.0),
        ("two-roller", "v", -13.0),
        ("two-roller", "d1x", -1.0),
        ("two-roller", "mu", -0.1),
        ("two-roller", "h0", 150e-6),
        ("two-roller", "h0", 200e-6),
        ("two-roller", "h1", 0.5),
        ("two-roller", "kby", float("nan")),
        ("two-roller", "m1", float("inf")),
        ("two-roller", "slip1", -1.0),
        ("single-slip", "mu", 60.0),
        ("single-slip", "slip", 0.0),
        ("single-stick", "kbx", 0.0),
        ("two-roller-stick", "omega1", 0.0),
        ("two-roller", "nonsense", 1.0),
    ],
)
def test_bad_values_are_refused_with_key_and_value(name: str, key: str, value: float) -> None:
    with pytest.raises(ParameterError) as info:
        get_model(name).parameters({key: value})
    message = str(info.value)
    assert message.startswith(f"{key} = "), message
    assert repr(float(value)) in message or "nan" in message or "inf" in message


def test_mu_limit_is_the_vanishing_denominator() -> None:
    model = get_model("single-slip")
    p = model.parameters()
    (thr,) = model.driving_threshold(p)
    cot_hat = 1.0 / math.tan(math.acos(1.0 / (1.0 + thr)))
    model.parameters(mu=0.999 * cot_hat)
    with pytest.raises(ParameterError, match="mu"):
        model.parameters(mu=1.001 * cot_hat)


def test_slip_at_the_nip_entry_is_refused_but_either_side_is_fine() -> None:
    model = get_model("single-slip")
    (thr,) = model.driving_threshold(model.parameters())
    with pytest.raises(ParameterError, match="slip"):
        model.parameters(slip=float(thr))
    assert "inside" in model.regime(model.parameters(slip=0.99 * float(thr)))["roller"]
    assert "drives" in model.regime(model.parameters(slip=1.01 * float(thr)))["roller"]


def test_array_parameters_are_checked_elementwise() -> None:
    model = get_model("two-roller")
    p = model.parameters(kby=np.linspace(4e11, 1.2e12, 5))
    assert p.shape == (5,)
    with pytest.raises(ParameterError, match=r"^kby = -1\.0"):
        model.parameters(kby=np.array([4e11, -1.0]))


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "calstudy", *args], capture_output=True, text=True, check=False)


def test_cli_refuses_bad_value_nonzero_exit() -> None:
    out = _cli("eig", "two-roller", "--set", "m1=-5")
    assert out.returncode != 0
    assert "m1 = -5.0" in out.stderr and "> 0" in out.stderr
    out = _cli("eig", "two-roller", "--set", "colour=3")
    assert out.returncode != 0 and "colour" in out.stderr
    out = _cli("eig", "two-roller", "--set", "kby=lots")
    assert out.returncode != 0 and "kby" in out.stderr and "lots" in out.stderr


def test_cli_help_lists_every_key_with_unit() -> None:
    out = _cli("eig", "--help")
    assert out.returncode == 0
    for model in MODELS.values():
        for spec in model.specs:
            assert f"{spec.key:<8} [{spec.unit}]" in out.stdout


def test_cli_json_contract() -> None:
    out = _cli("eig", "two-roller", "--set", "kby=9e11", "--format", "json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["model"] == "two-roller"
    assert data["parameters"]["kby"] == 9e11
    assert set(data["parameters"]) == {s.key for s in get_model("two-roller").specs}
    freqs = [e["frequency_hz"] for e in data["eigenvalues"]]
    assert len(freqs) == 4 and freqs == sorted(freqs) and min(freqs) >= 0
    for e in data["eigenvalues"]:
        assert {"growth_rate", "frequency_hz", "damping_ratio"} <= set(e)


def test_cli_bench_json_contract() -> None:
    out = _cli("bench", "--format", "json", "--quick", "--points", "50")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    keys = (
        "linear_points_per_s",
        "eig_only_points_per_s",
        "numpy_eig_points_per_s",
        "rhs_evals_per_s",
        "rhs_single_evals_per_s",
        "rhs_naive_evals_per_s",
    )
    for key in keys:  # the interface promised for `calstudy bench --format json`: at least these
        assert data[key] > 0
