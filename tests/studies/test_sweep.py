"""Declared sweeps: grid, chunked eigenanalysis, tracking, critical values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from calstudy.data.netcdf import check_cf, read_dataset, write_dataset
from calstudy.numerics.eigen import eigenanalysis
from calstudy.numerics.linearization import linearize
from calstudy.physics.models import get_model
from calstudy.studies.sweep import assemble_linear, grid_dataset, linear_chunk, nominal_dataset, sweep_spec_from_config

DAMPING = {
    "model": "two-roller",
    "axes": [{"name": "d_scale", "keys": ["d1x", "d1y", "d2x", "d2y"], "relative": True, "start": 0.0, "stop": 2.0, "num": 9}],
}


def _run(entry: dict, chunks: int = 1, name: str = "s"):
    grid = grid_dataset(sweep_spec_from_config(name, entry))
    return grid, assemble_linear(grid, [linear_chunk(grid, i, chunks) for i in range(chunks)])


def test_chunks_give_the_same_result_as_one_job() -> None:
    _, one = _run(DAMPING, 1)
    _, three = _run(DAMPING, 3)
    np.testing.assert_array_equal(one["growth_rate"].values, three["growth_rate"].values)


def test_compiled_vector_pass_is_decided_by_the_chunk_not_the_block(monkeypatch: pytest.MonkeyPatch) -> None:
    """A chunk solved in blocks takes the compiled vector pass in every block when the chunk is large enough."""
    from calstudy.numerics import eigen
    from calstudy.studies import sweep

    calls = []
    compiled_finish = eigen._finish_compiled
    monkeypatch.setattr(eigen, "_finish_compiled", lambda *a: calls.append(len(a[0])) or compiled_finish(*a))
    monkeypatch.setattr(sweep, "BLOCK", 4)
    monkeypatch.setattr(eigen, "COMPILED_FINISH_MIN_SIZE", 9 * 8 * 8)  # the 9 points of DAMPING, 8 x 8
    _, one = _run(DAMPING, 1)
    assert calls == [4, 4, 1]  # blocks of 4 points, each below the size alone
    calls.clear()
    _, three = _run(DAMPING, 3)
    assert calls == []  # chunks of 3 points: the numpy pass
    np.testing.assert_allclose(one["growth_rate"].values, three["growth_rate"].values, rtol=1e-12, atol=1e-12)


def test_sweep_values_match_pointwise_linearisation() -> None:
    grid, lin = _run(DAMPING)
    model = get_model("two-roller")
    for i in (0, 4, 8):
        scale = float(grid["d_scale"][i])
        p = model.parameters({k: 400.0 * scale for k in ("d1x", "d1y", "d2x", "d2y")})
        eig = eigenanalysis(linearize(model, p))
        ref = np.sort(eig.eigenvalues[:4].real)
        np.testing.assert_allclose(np.sort(lin["growth_rate"].values[i]), ref, rtol=1e-8, atol=1e-12)
        assert float(grid["d1x"][i]) == pytest.approx(400.0 * scale)


def test_undamped_end_is_marginal_not_unstable() -> None:
    """d = 0: the two-roller model's eigenvalues are imaginary (λ² real), σ = 0 within round-off."""
    _, lin = _run(DAMPING)
    sigma = lin["growth_rate"].isel(d_scale=0)
    tol = lin["growth_rate_tolerance"].isel(d_scale=0)
    assert np.all(np.abs(sigma) <= tol)
    assert np.all(np.isnan(lin["critical_value"].values))  # no spurious crossing from round-off


def test_x_mode_growth_rate_is_bearing_damping() -> None:
    """Single-slip without sticking point: σ of the x-mode is -dx/(2m) exactly (Eq. (10) + bearing damping)."""
    entry = {
        "model": "single-slip",
        "parameters": {"dy": 10.0},
        "axes": [{"name": "dx_value", "keys": ["dx"], "relative": False, "start": 0.0, "stop": 100.0, "num": 5}],
    }
    _, lin = _run(entry)
    m = get_model("single-slip").parameters().m
    x_mode = int(np.argmin(np.abs(lin["frequency"].isel(dx_value=-1).values - 17.3)))
    np.testing.assert_allclose(
        lin["growth_rate"].isel(mode=x_mode).values, -lin["dx_value"].values / (2 * m), rtol=1e-9, atol=1e-14
    )
    assert np.isnan(lin["critical_value"].values[x_mode])  # σ = 0 at dx = 0 is marginal, not a crossing


def test_divergence_critical_value_matches_sherman_morrison() -> None:
    """A real crossing: soft upper bearings in x diverge under the nip preload's negative geometric
    stiffness (-P/D). The root-finder's critical k1x must equal the Sherman–Morrison root of
    det(K + N) = 0, an independent route (λ = 0 at a divergence)."""
    model = get_model("two-roller")
    entry = {
        "model": "two-roller",
        "parameters": {"kby": 8.5e12},
        "axes": [
            {"name": "k1x_value", "keys": ["k1x"], "relative": False, "start": 1e6, "stop": 2e7, "num": 20, "spacing": "log"}
        ],
    }
    _, lin = _run(entry)
    crossed = np.nonzero(np.isfinite(lin["critical_value"].values))[0]
    assert len(crossed) == 1
    k_crit = float(lin["critical_value"].values[crossed[0]])
    assert float(lin["critical_frequency"].values[crossed[0]]) == pytest.approx(0.0, abs=1e-6)
    k0 = 1e7
    s0 = linearize(model, model.parameters(kby=8.5e12, k1x=k0)).stiffness
    expected = k0 - 1.0 / np.linalg.inv(s0)[0, 0]  # det(S0 + (k - k0) e1 e1ᵀ) = 0
    assert k_crit == pytest.approx(expected, rel=1e-7)
    # below it the static mode grows, above it all modes are stable (no damping-free flutter)
    assert lin["max_growth_rate"].isel(k1x_value=0) > 0 > lin["max_growth_rate"].isel(k1x_value=-1)


def test_two_dimensional_map_and_dataset_round_trip(tmp_path) -> None:
    entry = {
        "model": "two-roller",
        "axes": [
            {
                "name": "d_scale",
                "keys": ["d1x", "d1y", "d2x", "d2y"],
                "relative": True,
                "spacing": "log",
                "start": 1e-3,
                "stop": 1.0,
                "num": 4,
            },
            {"name": "kby_scale", "keys": ["kby"], "relative": True, "spacing": "log", "start": 0.1, "stop": 10.0, "num": 3},
        ],
    }
    _, lin = _run(entry, 2)
    assert lin["growth_rate"].dims == ("d_scale", "kby_scale", "mode")
    check_cf(lin)
    path = write_dataset(lin, tmp_path / "map.nc", config_hash="abc", history="test")
    back = read_dataset(path)
    np.testing.assert_array_equal(back["growth_rate"].values, lin["growth_rate"].values)
    assert back.attrs["config_sha256"] == "abc" and "calstudy_version" in back.attrs
    assert list(back["mode_label"].values) == list(lin["mode_label"].values)


@pytest.mark.parametrize(
    ("patch", "fragment"),
    [
        ({"keys": ["nonsense"]}, "sweeps.s.axes[0].keys"),
        ({"start": -1.0}, "d1x = -400.0"),
        ({"spacing": "cubic"}, "sweeps.s.axes[0].spacing"),
        ({"spacing": "log", "start": 0.0}, "sweeps.s.axes[0].start = 0.0"),
        ({"name": "not an identifier"}, "sweeps.s.axes[0].name"),
    ],
)
def test_bad_sweep_entries_name_the_location(patch: dict, fragment: str) -> None:
    entry = {"model": "two-roller", "axes": [{**DAMPING["axes"][0], **patch}]}
    with pytest.raises(ValueError, match=None) as info:
        sweep_spec_from_config("s", entry)
    assert fragment in str(info.value)


def test_bad_model_and_base_parameters_are_refused() -> None:
    with pytest.raises(ValueError, match=r"sweeps\.s\.model"):
        sweep_spec_from_config("s", {"model": "three-roller", "axes": DAMPING["axes"]})
    with pytest.raises(ValueError, match=r"sweeps.s.parameters: kby = -1.0"):
        sweep_spec_from_config("s", {"model": "two-roller", "parameters": {"kby": -1.0}, "axes": DAMPING["axes"]})


def test_nominal_dataset_matches_eigenanalysis() -> None:
    ds = nominal_dataset("two-roller", {"kby": 9e11})
    model = get_model("two-roller")
    eig = eigenanalysis(linearize(model, model.parameters(kby=9e11)))
    np.testing.assert_allclose(ds["frequency"].values, eig.frequency_hz[:4], rtol=1e-12)
    assert "driven by the paper" in ds.attrs["regime"]
    assert ds["growth_rate"].attrs["units"] == "1/s"
    assert math.isclose(float(ds["frequency"].max()), float(eig.frequency_hz[:4].max()))


# -- validity (issue 8) -----------------------------------------------------------------------------


def _direct_margins(model, p) -> tuple[dict[str, float], np.ndarray]:
    """The premises evaluated directly at one point, quasi-stationary for the point's least stable mode
    (found here by hand: the largest real part among the modes)."""
    from calstudy.physics.premises import premises

    lam = eigenanalysis(linearize(model, p)).eigenvalues[: len(model.dofs)]
    judged = lam[int(np.argmax(lam.real))]
    checks = premises(model, p, frequencies_hz=np.array([abs(judged.imag) / (2 * math.pi)]))
    return {name: float(np.asarray(c.margin)) for name, c in checks.items()}, lam


def test_stored_premise_margins_equal_the_direct_evaluation() -> None:
    from calstudy.physics.premises import applicable_premises

    model = get_model("two-roller")
    entry = {
        "model": "two-roller",
        "axes": [
            {"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.01, "stop": 10.0, "num": 7, "spacing": "log"}
        ],
    }
    grid, lin = _run(entry, 3)
    names = list(applicable_premises(model))
    assert list(lin["premise"].values) == names
    assert lin["premise_margin"].dims == ("kby_scale", "premise") and lin["valid"].dims == ("kby_scale",)
    for i in (0, 3, 6):
        p = model.parameters(kby=float(grid["kby"][i]))
        direct, _ = _direct_margins(model, p)
        stored = lin["premise_margin"].isel(kby_scale=i)
        for name in names:
            assert float(stored.sel(premise=name)) == pytest.approx(direct[name], rel=1e-10, abs=1e-12), name
        assert int(lin["valid"][i]) == int(all(direct[n] > 0 for n in names))
    # chunks written without margins: the merge evaluates them itself, to the same numbers
    bare = [linear_chunk(grid, i, 2).drop_vars(["premise_margin", "premise"]) for i in range(2)]
    again = assemble_linear(grid, bare)
    np.testing.assert_allclose(again["premise_margin"].values, lin["premise_margin"].values, rtol=1e-12)


def test_nominal_premises_equal_the_direct_evaluation() -> None:
    model = get_model("two-roller-stick")
    ds = nominal_dataset("two-roller-stick", {"slip1": 0.02, "slip2": 0.02})
    direct, _ = _direct_margins(model, model.parameters(slip1=0.02, slip2=0.02))
    for name in ds["premise"].values:
        assert float(ds["premise_margin"].sel(premise=name)) == pytest.approx(direct[str(name)], rel=1e-10, abs=1e-12)
    assert int(ds["valid"]) == int(all(v > 0 for v in direct.values()))


def test_critical_min_margin_is_the_direct_evaluation_at_the_root() -> None:
    """The margins at a critical value are those of the parameters at the root itself."""
    model = get_model("two-roller")
    entry = {
        "model": "two-roller",
        "parameters": {"kby": 8.5e12},
        "axes": [
            {"name": "k1x_value", "keys": ["k1x"], "relative": False, "start": 1e6, "stop": 2e7, "num": 20, "spacing": "log"}
        ],
    }
    _, lin = _run(entry)
    crossed = np.nonzero(np.isfinite(lin["critical_value"].values))[0]
    assert len(crossed) == 1
    assert np.all(np.isnan(np.delete(lin["critical_min_margin"].values, crossed)))
    from calstudy.physics.premises import premises

    k_crit = float(lin["critical_value"].values[crossed[0]])
    f_crit = float(lin["critical_frequency"].values[crossed[0]])
    checks = premises(model, model.parameters(kby=8.5e12, k1x=k_crit), frequencies_hz=np.array([abs(f_crit)]))
    direct = min(float(c.margin) for c in checks.values())
    assert float(lin["critical_min_margin"].values[crossed[0]]) == pytest.approx(direct, rel=1e-9, abs=1e-12)


def test_mode_validity_judges_each_mode_by_its_own_period() -> None:
    """``mode_valid``: the premises evaluated with one mode's frequency at a time all hold. At Table 1
    the ~185 Hz nip mode misses the quasi-stationary ratio of ten (docs/premises.md), the others hold."""
    from calstudy.physics.premises import premises

    model = get_model("two-roller")
    entry = {
        "model": "two-roller",
        "axes": [{"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.1, "stop": 3.0, "num": 5, "spacing": "log"}],
    }
    grid, lin = _run(entry)
    for i in range(5):
        p = model.parameters(kby=float(grid["kby"][i]))
        for j in range(4):
            f = abs(float(lin["frequency"].values[i, j]))
            holds = all(float(c.margin) > 0 for c in premises(model, p, frequencies_hz=np.array([f])).values())
            assert int(lin["mode_valid"].values[i, j]) == int(holds), (i, j)
    # Table 1: the point is valid (its least stable mode, ~30 Hz, holds every premise), while the
    # ~185 Hz mode, judged on its own, misses the quasi-stationary ratio
    nominal = nominal_dataset("two-roller")
    high = int(np.argmax(nominal["frequency"].values))
    assert int(np.argmax(nominal["growth_rate"].values)) != high
    assert int(nominal["valid"]) == 1 and list(nominal["mode_valid"].values) == [int(j != high) for j in range(4)]


def test_critical_value_where_the_midpoint_eigenvalue_loses_the_bracket() -> None:
    """Both rollers driving, x-modes detuned by -0.1 %: on a coarse linear grid the eigenvalue
    nearest the midpoint of the crossing interval belongs to another mode at one end (brentq got
    no bracket and the sweep failed); the continued mode gives the root that a fine grid gives."""
    from calstudy.studies.tuning import resolve_sweep_entry

    def critical(spacing: str, num: int) -> np.ndarray:
        entry = {
            "model": "two-roller",
            "parameters": {"slip1": 0.01},
            "tune": {"key": "omega1", "target": "frequency_ratio", "modes": ["x1", "x2"], "value": 1.0},
            "axes": [
                {
                    "name": "d_scale",
                    "keys": ["d1x", "d1y", "d2x", "d2y"],
                    "relative": True,
                    "spacing": spacing,
                    "start": 0.1,
                    "stop": 10.0,
                    "num": num,
                }
            ],
        }
        resolved = resolve_sweep_entry(entry, {})
        resolved["parameters"]["omega1"] *= 0.999
        _, lin = _run(resolved)
        return lin["critical_value"].values

    coarse, fine = critical("linear", 9), critical("log", 81)
    assert np.isfinite(coarse).sum() == 1
    np.testing.assert_allclose(coarse, fine, rtol=1e-8)


@pytest.mark.parametrize("slip", [-0.01, 0.01])
def test_nominal_nip_coupling_is_the_closed_form_one_sided_coupling(slip: float) -> None:
    """Eq. (10): K + N is upper triangular (no ∂F_y/∂x) and its xy entry is k_by r f_k2 (Eq. (11))."""
    from calstudy.physics.closed_forms import single_slip_matrices

    model = get_model("single-slip")
    ds = nominal_dataset("single-slip", {"slip": slip})
    _, _, stiffness = single_slip_matrices(model.parameters(slip=slip))
    assert float(ds["nip_coupling_x_from_y"]) == pytest.approx(abs(stiffness[0, 1]), rel=1e-6)
    assert float(ds["nip_coupling_y_from_x"]) <= 1e-9 * float(ds["nip_coupling_x_from_y"])


def test_grid_evaluated_in_blocks_is_the_grid_evaluated_at_once(monkeypatch) -> None:
    """Blocks of 7 points (so a block ends inside a row): every parameter as spec.parameters_at over the whole mesh."""
    import calstudy.studies.sweep as sweep

    entry = {
        "model": "two-roller",
        "axes": [
            {"name": "kby_scale", "keys": ["kby"], "relative": True, "start": 0.5, "stop": 2.0, "num": 5},
            {"name": "mu_value", "keys": ["mu"], "relative": False, "start": 0.1, "stop": 0.4, "num": 4},
        ],
    }
    spec = sweep_spec_from_config("g", entry)
    monkeypatch.setattr(sweep, "GRID_BLOCK", 7)
    grid = grid_dataset(spec)
    p = spec.parameters_at(np.meshgrid(*[a.values for a in spec.axes], indexing="ij"))
    for s in get_model("two-roller").specs:
        np.testing.assert_array_equal(grid[s.key].values, np.broadcast_to(np.asarray(p[s.key], float), spec.shape))


def test_grid_step_names_the_config_location_of_a_refused_point(tmp_path) -> None:
    """The grid job checks every point while it evaluates them; a refused one is reported at its config key."""
    from calstudy.pipeline.provenance import Provenance
    from calstudy.pipeline.steps import grid as grid_step

    entry = {
        "model": "two-roller",
        "axes": [{"name": "h0_value", "keys": ["h0"], "relative": False, "start": 1e-4, "stop": 1.0, "num": 4}],
    }
    with pytest.raises(ValueError, match=r"sweeps\.bad\.axes\[0\]\.start/stop: h0 = "):
        grid_step.run(
            sweep="bad",
            settings={"entry": entry, "base": {}},
            output=str(tmp_path / "g.nc"),
            provenance=Provenance(config_sha256="", command="test"),
        )
    assert not (tmp_path / "g.nc").exists()
