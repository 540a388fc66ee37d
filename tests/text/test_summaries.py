"""calstudy.text.summaries: the texts carry the right rows, counts, events and parameters (hand-built datasets).

Numbers and structure only: the expected sentences are rendered from the templates with the
expected numbers, so a change of wording does not fail here (the wording is tested in
``tests/text/test_text.py``).
"""

from __future__ import annotations

import contextlib
import io
import json
import re

import numpy as np
import pytest
import xarray as xr

from calstudy.presentation.report import markdown_to_html
from calstudy.studies.scan import SCAN_CLASSES
from calstudy.studies.verification import COLUMNS
from calstudy.text import summaries
from calstudy.text.templates import render

# -- helpers ------------------------------------------------------------------------------------


def table(rows: list[dict], **attrs) -> xr.Dataset:
    """A verification table with every column (and the premise columns); unspecified entries passing and consistent."""
    premise = {"premises_hold": 1, "first_premise_failure_s": np.nan, "failed_premises": ""}
    columns = [*COLUMNS, *(k for k in premise if k not in COLUMNS)]
    defaults = {"model": "two-roller", "case": "nominal", "mode": 0, "frequency_linear_hz": 30.0, "growth_rate_linear": -0.01}
    flags = ("growth_rate_judged_absolutely", "frequency_pass", "growth_rate_pass", "uncertainty_pass")
    flags += ("step_converged", "amplitude_linear")
    full = []
    for r in rows:
        row = {k: 0.0 for k in COLUMNS} | {k: 1 for k in flags} | {"growth_rate_judged_absolutely": 0} | premise | defaults | r
        if "growth_rate_nonlinear" not in r:
            row["growth_rate_nonlinear"] = row["growth_rate_linear"]
        s_lin, s_nl = row["growth_rate_linear"], row["growth_rate_nonlinear"]
        absolute = bool(row["growth_rate_judged_absolutely"])
        row["growth_rate_relative_difference"] = np.nan if absolute else (s_nl - s_lin) / abs(s_lin)
        row["growth_rate_relative_uncertainty"] = np.nan if absolute else row["growth_rate_uncertainty"] / abs(s_lin)
        full.append(row)
    data = {}
    for key in columns:
        values = [r[key] for r in full]
        text, whole = ("model", "case", "failed_premises"), ("mode", "periods", "premises_hold")
        dtype = str if key in text else int if key in whole or key in flags else float
        data[key] = ("row", np.array(values, dtype=dtype))
    base = {"growth_rate_tolerance": 5e-3, "frequency_tolerance": 1e-4, "integrator": "DOP853 test integrator"}
    return xr.Dataset(data, coords={"row": np.zeros(len(full), int)}, attrs=base | attrs)


def md_tables(md: str) -> list[list[list[str]]]:
    """Every pipe table of ``md`` as rows of cells (header first, separator dropped)."""
    out, block = [], []
    for line in [*md.splitlines(), ""]:
        if line.startswith("|"):
            block.append([c.strip() for c in line.strip().strip("|").split("|")])
        elif block:
            out.append([block[0], *block[2:]])
            block = []
    return out


def check_tables(md: str) -> None:
    """Every table row has as many cells as its header (no stray '|' in a cell), and renders as a table."""
    tables = md_tables(md)
    for t in tables:
        assert all(len(row) == len(t[0]) for row in t), t
    assert markdown_to_html(md).count("<table>") == len(tables)


def row_of(md: str, first_cell: str) -> list[str]:
    for t in md_tables(md):
        for row in t[1:]:
            if row[0].startswith(first_cell):
                return row
    raise AssertionError(f"no table row starting with {first_cell!r}")


# -- verification -------------------------------------------------------------------------------


def test_verification_summary_counts_and_names_the_worst_rows():
    t = table(
        [
            {"model": "single-slip", "case": "damped", "mode": 0, "growth_rate_nonlinear": -0.01 * (1 + 1e-6)},
            {"model": "two-roller", "case": "nominal", "mode": 3, "growth_rate_nonlinear": -0.01 * (1 - 2e-4)},
            {
                "model": "two-roller",
                "case": "stiff",
                "mode": 1,
                "frequency_relative_difference": 7e-6,
                "growth_rate_uncertainty": 3e-6,
            },
            {"case": "d0", "mode": 2, "growth_rate_linear": 0.0, "growth_rate_nonlinear": 2e-11, "growth_rate_uncertainty": 1e-11}
            | {"growth_rate_judged_absolutely": 1},
        ]
    )
    md = summaries.verification_summary(t)
    check_tables(md)
    lines = md.splitlines()
    per_model = ", ".join(
        [
            render("verification.model_rows", model="single-slip", rows=1),
            render("verification.model_rows", model="two-roller", rows=3),
        ]
    )
    points = ", ".join(render("verification.point", case=c) for c in ("damped", "nominal", "stiff", "d0"))
    assert lines[0] == render("verification.head", rows=4, per_model=per_model, points=points)
    assert render("verification.all_pass", rows=4) in lines
    passes = [ln for ln in lines if ln.startswith("- **") and " of 4 rows" in ln]
    assert len(passes) == 5 and all(ln.endswith(": 4 of 4 rows") for ln in passes)
    assert [ln.split("`")[1] for ln in passes] == list(summaries.CRITERIA)
    (worst,) = [tb for tb in md_tables(md) if len(tb[0]) == 10]
    assert [r[1:6] for r in worst[1:]] == [
        ["0.0002", "±0.005", "two-roller", "nominal", "3"],
        ["7e-06", "±0.0001", "two-roller", "stiff", "1"],
        ["0.0003", "0.0005", "two-roller", "stiff", "1"],
        ["0.667", "1", "two-roller", "d0", "2"],  # the absolute row is judged against 3 u: |2e-11| / 3e-11
    ]
    assert worst[4][7:] == ["0", "2e-11", "1e-11"]
    # the growth-rate criterion counts the one row judged absolutely
    text = render("verification.criterion.growth_rate_pass", tolerance="0.5", absolute=1, coverage="3")
    assert render("verification.criterion_line", name="growth rate", key="growth_rate_pass", text=text, passed=4, rows=4) in lines
    assert render("verification.attribute", name=render("verification.attr.integrator"), value="DOP853 test integrator") in lines
    # attribute absent (dropped on concatenation)
    assert render("verification.attribute_missing", name=render("verification.attr.step_criterion")) in lines
    failing = lines.index("## " + render("verification.failing"))
    assert lines[failing + 2] == render("verification.none_failing")


def test_verification_summary_flags_failing_rows_with_their_reasons():
    t = table(
        [
            {"model": "two-roller", "case": "nominal", "mode": 0},
            {
                "model": "two-roller-stick",
                "case": "d0",
                "mode": 1,
                "frequency_linear_hz": 27.42,
                "growth_rate_linear": -0.02,
                "growth_rate_nonlinear": -0.0202,
                "growth_rate_pass": 0,
                "amplitude_linear": 0,
                "growth_rate_amplitude_change": 6e-10,
                "growth_rate_fit_uncertainty": 1.2e-10,
                "growth_rate_half_amplitude_uncertainty": 1.6e-10,
            },
        ]
    )
    md = summaries.verification_summary(t)
    check_tables(md)
    lines = md.splitlines()
    assert render("verification.some_pass", passed=1, rows=2) in lines
    counts = {ln.split("`")[1]: ln.rsplit(": ", 1)[1] for ln in lines if ln.startswith("- **") and " of 2 rows" in ln}
    assert counts == {
        k: "1 of 2 rows" if k in ("growth_rate_pass", "amplitude_linear") else "2 of 2 rows" for k in summaries.CRITERIA
    }
    assert summaries.failed_criteria(t, 1) == [summaries.CRITERIA["growth_rate_pass"], summaries.CRITERIA["amplitude_linear"]]
    assert summaries.failed_criteria(t, 0) == []
    growth = render("verification.why.growth_rate_pass", difference="-0.0002", percent="1 %", tolerance="0.5")
    # bound = 3 sqrt(1.2² + 1.6²) 1e-10 = 6e-10 ... change 6e-10 is exactly 1 times it
    amplitude = render("verification.why.amplitude_linear", change="6e-10", ratio="1", coverage="3", bound="6e-10")
    reasons = "; ".join(
        [
            render("verification.reason", name=summaries.CRITERIA["growth_rate_pass"], why=growth),
            render("verification.reason", name=summaries.CRITERIA["amplitude_linear"], why=amplitude),
        ]
    )
    expected = render("verification.failing_row", model="two-roller-stick", case="d0", mode=1, frequency="27.42", reasons=reasons)
    assert [ln for ln in lines if ln.startswith("- `")] == [expected]


def test_verification_summary_on_concatenated_tables_addresses_rows_by_position():
    a = table([{"model": "single-slip", "mode": 0}, {"model": "single-slip", "mode": 1}])
    b = table([{"model": "two-roller", "mode": 0, "frequency_pass": 0, "frequency_relative_difference": 2e-4}])
    md = summaries.verification_summary(xr.concat([a, b], "row"))
    assert md.splitlines()[0].startswith(render("verification.head", rows=3, per_model="", points="").split("(")[0])
    why = render("verification.why.frequency_pass", difference="0.0002", tolerance="0.0001")
    reasons = render("verification.reason", name=summaries.CRITERIA["frequency_pass"], why=why)
    row = render("verification.failing_row", model="two-roller", case="nominal", mode=0, frequency="30", reasons=reasons)
    assert [ln for ln in md.splitlines() if ln.startswith("- `")] == [row]


def test_empty_verification_table():
    t = table([{"mode": 0}]).isel(row=slice(0, 0))
    assert summaries.verification_summary(t) == render("verification.empty")


# -- beyond --------------------------------------------------------------------------------------


def beyond(slips: bool = True, step_checks: bool = True) -> xr.Dataset:
    """One mode (2, 30 Hz, σ = -0.5), two amplitudes; the larger lifts off at 0.2 s, sticks (lower nip) at 0.4 s,
    and its contact premise fails at 0.2 s (the smaller keeps every premise)."""
    gap = 1.3e-4
    ratios = np.array([1e-3, 10.0])
    t = np.array([0.1, 0.3, 0.5, 0.7])
    env = np.zeros((1, 2, 4, 2))
    env[0, 0] = np.outer(1.3e-7 * np.exp(-0.5 * t), [1.0, 0.5])
    env[0, 1] = [[1e-3, 2e-4], [8e-4, 1e-4], [7e-4, 1e-4], [np.nan, np.nan]]
    wt = np.array([[t, [0.1, 0.3, 0.5, np.nan]]])
    stick = np.full((1, 2, 2), np.nan)
    if slips:
        stick[0, 1, 1] = 0.4
    data = {
        "envelope": (("mode", "amplitude", "window", "dof"), env),
        "window_time": (("mode", "amplitude", "window"), wt),
        "modal_amplitude": (("mode", "amplitude", "window"), np.array([[np.exp(-0.5 * t), [0.9, 0.6, 0.5, np.nan]]])),
        "contact_fraction": (("mode", "amplitude", "window"), np.array([[[1, 1, 1, 1], [1, 0.4, 0.3, np.nan]]], float)),
        "first_stick_time": (("mode", "amplitude", "roller"), stick),
        "first_lift_off_time": (("mode", "amplitude"), np.array([[np.nan, 0.2]])),
        "contact_fraction_total": (("mode", "amplitude"), np.array([[1.0, 0.55]])),
        "late_growth_rate": (("mode", "amplitude"), np.array([[-0.49, np.nan]])),
        "late_growth_rate_se": (("mode", "amplitude"), np.array([[0.01, np.nan]])),
        "duration": (("mode", "amplitude"), np.array([[0.8, 0.6]])),
        "envelope_ratio": (("mode", "amplitude"), np.array([[0.74, 0.7]])),
        "growth_rate_fit": (("mode", "amplitude"), np.array([[-0.5001, np.nan]])),
        "growth_rate_fit_uncertainty": (("mode", "amplitude"), np.array([[1e-4, np.nan]])),
        "envelope_step_change": (("mode", "amplitude"), np.array([[np.nan, 0.012 if step_checks else np.nan]])),
        "motion": (("mode", "amplitude"), np.array([["linear: decays at the linear rate", "drops to 70 %, test words"]])),
        "premises_hold": (("mode", "amplitude"), np.array([[1, 0]], dtype=np.int8)),
        "first_premise_failure_s": (("mode", "amplitude"), np.array([[np.nan, 0.2]])),
        "failed_premises": (("mode", "amplitude"), np.array([["", "contact,stick_zone_friction"]])),
        "growth_rate_linear": (("mode",), np.array([-0.5])),
        "frequency_linear_hz": (("mode",), np.array([30.0])),
        "threshold_lift_off": (("mode",), np.array([0.71 * gap])),
        "threshold_stick_upper": (("mode",), np.array([np.inf if slips else np.nan])),
        "threshold_stick_lower": (("mode",), np.array([5.3 * gap if slips else np.nan])),
    }
    coords = {
        "mode": [2],
        "amplitude": ratios * gap,
        "amplitude_ratio": ("amplitude", ratios),
        "window": np.arange(4),
        "dof": ["x", "y"],
        "roller": ["upper", "lower"],
    }
    attrs = {
        "model": "two-roller" if slips else "two-roller-stick",
        "case": "nominal",
        "lift_off_compression": gap,
        "slip_speeds": json.dumps({"upper": 0.1333, "lower": 0.1333} if slips else {}),
        "time_step": 2.7e-4,
        "time_step_impacting": 6.75e-5,
        "duration": 0.8,
        "integrator": "DOP853 test",
        "classification": "test classification words",
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def test_beyond_summary_reports_events_thresholds_and_the_step_check():
    md = summaries.beyond_summary(beyond())
    check_tables(md)
    lines = md.splitlines()
    assert "## " + render("beyond.mode", mode=2, frequency="30", sigma="-0.5", kind=render("beyond.decays")) in lines
    thresholds = [
        render("beyond.threshold_lift_off", value=render("beyond.threshold", ratio="0.71")),
        render("beyond.threshold_stick", roller="upper", value=render("beyond.threshold_never")),
        render("beyond.threshold_stick", roller="lower", value=render("beyond.threshold", ratio="5.3")),
    ]
    assert render("beyond.thresholds", items="; ".join(thresholds)) in lines
    small, large = row_of(md, "0.001"), row_of(md, "10")
    header = md_tables(md)[0][0]
    col = {name: i for i, name in enumerate(header)}
    assert len(header) == 11  # two sticking-point columns (upper, lower), the premises
    assert large[col[render("beyond.column.stick", roller="lower")]] == "0.4"
    assert large[col[render("beyond.column.stick", roller="upper")]] == render("beyond.never")
    lift = col[render("beyond.column.lift_off")]
    assert large[lift] == "0.2" and small[lift] == render("beyond.never")
    contact = col[render("beyond.column.contact")]
    assert large[contact] == "55 %" and small[contact] == "100 %"
    assert large[col[render("beyond.column.envelope")]] == "0.7"
    # linear model over the windows actually present: exp(-0.5 (0.7 - 0.1)) and exp(-0.5 (0.5 - 0.1))
    linear = col[render("beyond.column.linear")]
    assert small[linear] == f"{np.exp(-0.3):.3g}" and large[linear] == f"{np.exp(-0.2):.3g}"
    late = col[render("beyond.column.late")]
    assert large[late] == render("beyond.run_too_short")
    assert small[late] == render("beyond.estimate", value="-0.49", uncertainty="0.01")
    fit = col[render("beyond.column.fit")]
    assert small[fit] == render("beyond.estimate", value="-0.5001", uncertainty="0.0001") and large[fit] == render(
        "beyond.no_fit"
    )
    assert render("beyond.motion", ratio="10", motion="drops to 70 %, test words") in lines
    relative = render("beyond.relative", value="-0.0002")
    smallest = render(
        "beyond.smallest",
        ratio="0.001",
        fit="-0.5001",
        uncertainty="0.0001",
        sigma="-0.5",
        difference="-0.0001",
        relative=relative,
    )
    assert smallest in lines
    assert lines[-3:] == [
        render("beyond.step_change", mode=2, ratio="10", change="0.012"),
        "",
        render("beyond.largest_step_change", percent="1.2 %", mode=2, ratio="10", checked=1, runs=2),
    ]
    speeds = ", ".join(render("beyond.slip_speed", roller=r, speed="0.133") for r in ("upper", "lower"))
    assert lines[0].endswith(render("beyond.slip_speeds", speeds=speeds))


def test_beyond_summary_without_slip_or_step_checks_says_so():
    md = summaries.beyond_summary(beyond(slips=False, step_checks=False))
    check_tables(md)
    lines = md.splitlines()
    assert lines[0].endswith(render("beyond.no_slip"))
    assert len(md_tables(md)[0][0]) == 9  # no sticking-point columns
    lift_off = render("beyond.threshold_lift_off", value=render("beyond.threshold", ratio="0.71"))
    assert render("beyond.thresholds", items=lift_off) in lines  # no sticking-point thresholds
    assert lines[-1] == render("beyond.no_step_check")


# -- scans ----------------------------------------------------------------------------------------


def scan(model: str, flutter, divergence, marginal, slip1, slip2, seed: int = 7) -> xr.Dataset:
    n = len(flutter)
    data = {
        "omega1": ("sample", np.linspace(100.0, 200.0, n), {"units": "rad/s"}),
        "omega2": ("sample", np.full(n, 100.0), {"units": "rad/s"}),
        "kby": ("sample", np.logspace(9, 12, n), {"units": "N/m^2"}),
        "slip1": ("sample", np.asarray(slip1, float), {"units": "1"}),
        "slip2": ("sample", np.asarray(slip2, float), {"units": "1"}),
        "max_growth_rate": ("sample", np.linspace(-1.0, 2.5, n), {"units": "1/s"}),
        "flutter": ("sample", np.asarray(flutter, np.int8)),
        "divergence": ("sample", np.asarray(divergence, np.int8)),
        "marginal": ("sample", np.asarray(marginal, np.int8)),
    }
    box = {"omega1": [31.4, 377.0, False], "kby": [8.5e8, 8.5e12, True], "slip1": [1e-3, 0.1, True]}
    return xr.Dataset(data, attrs={"model": model, "seed": seed, "box": json.dumps(box)})


def test_scan_summary_counts_classes_and_slip_signs():
    a = scan(
        "two-roller",
        flutter=[1, 1, 0, 0, 0, 1],
        divergence=[0, 1, 0, 1, 0, 0],
        marginal=[0, 0, 1, 0, 0, 0],
        slip1=[0.01, -0.02, 0.01, 0.01, -0.01, 0.03],
        slip2=[0.02, -0.01, -0.01, -0.02, 0.01, 0.01],
    )
    md = summaries.scan_summary([a])
    check_tables(md)
    counts_table, box, signs, *_ = md_tables(md)
    assert counts_table[1] == ["two-roller", "6", "7", "1", "1", "1", "2", "1", "2.5"]
    assert counts_table[0][3:8] == list(SCAN_CLASSES)
    groups = ("scan.both_positive", "scan.both_negative", "scan.first_positive", "scan.first_negative")
    assert [r[1:] for r in signs[1:]] == [
        [render(groups[0]), "2", "2", "0"],
        [render(groups[1]), "1", "1", "1"],
        [render(groups[2]), "2", "0", "1"],
        [render(groups[3]), "1", "0", "0"],
    ]
    line = render("scan.slip_signs_line", model="two-roller", same_flutter=3, same=3, opposite_flutter=0, opposite=3)
    assert line in md.splitlines()
    log = render("scan.log_uniform")
    assert [r[:3] for r in box[1:]] == [
        ["omega1 [rad/s]", "31.4", "377"],
        ["kby [N/m^2]", "8.5e+08", "8.5e+12"],
        ["slip1 [1]", "0.001", "0.1"],
    ]
    assert [r[3] for r in box[1:]] == [render("scan.uniform"), log, log + render("scan.random_sign")]
    reproduce = md.splitlines()[-1]
    assert "random_stability_scan('two-roller', samples=6, seed=7)" in reproduce and "`3 2`" in reproduce


def test_scan_summary_command_reproduces_a_real_scan():
    from calstudy.studies.scan import random_stability_scan

    ds = random_stability_scan("two-roller-stick", samples=40, seed=3)
    md = summaries.scan_summary([ds])
    check_tables(md)
    cmd = re.search(r'`python -c "(.+?)"` \D+ `(\d+) (\d+)`', md)
    assert cmd is not None
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(cmd.group(1), {})
    assert out.getvalue().split() == [cmd.group(2), cmd.group(3)]
    assert int(cmd.group(2)) == int(ds["flutter"].sum())


def test_scan_summary_needs_a_scan():
    with pytest.raises(ValueError, match="at least one"):
        summaries.scan_summary([])


# -- mechanism -------------------------------------------------------------------------------------


def mechanism(freqs=(20.0, 35.0), sigma=(-0.1, 0.3)) -> tuple[xr.Dataset, xr.Dataset]:
    dofs = ["x", "y"]
    stiff = np.array([[1e8, 5e9], [2e5, 3e8]])
    damp = np.array([[400.0, 0.0], [0.0, 400.0]])
    c_s = np.zeros((2, 2, 2))
    c_d = np.zeros((2, 2, 2))
    c_s[0] = [[0.01, -0.002], [0.0, 0.0]]
    c_d[0] = [[-0.05, 0.0], [0.0, -0.001]]
    c_s[1] = [[0.0, 0.4], [-0.02, 0.0]]
    c_d[1] = [[-0.03, 0.0], [0.0, -0.1]]
    contrib = xr.Dataset(
        {
            "growth_rate": ("mode", np.asarray(sigma)),
            "frequency": ("mode", np.asarray(freqs)),
            "stiffness": (("dof", "dof_col"), stiff),
            "damping": (("dof", "dof_col"), damp),
            "stiffness_contribution_real": (("mode", "dof", "dof_col"), c_s),
            "damping_contribution_real": (("mode", "dof", "dof_col"), c_d),
        },
        coords={"mode": [0, 1], "dof": dofs, "dof_col": dofs},
        attrs={"model": "toy"},
    )
    params = ["m1", "omega1", "kby", "d1x"]
    elast = np.array([[0.02, -0.5], [np.nan, np.nan], [-0.01, 0.9], [-0.05, 0.0]])
    sens = xr.Dataset(
        {
            "growth_rate": ("mode", np.asarray(sigma)),
            "frequency": ("mode", np.asarray(freqs)),
            "growth_rate_elasticity": (("parameter", "mode"), elast),
            "parameter_unit": ("parameter", np.array(["kg", "rad/s", "N/m^2", "N s/m"], dtype=object)),
        },
        coords={"parameter": params, "mode": [0, 1]},
        attrs={"model": "toy", "parameters": json.dumps({"m1": 6447.0, "omega1": 108.7, "kby": 8.5e11, "d1x": 400.0})},
    )
    return contrib, sens


def test_mechanism_summary_ranks_entries_and_parameters_with_their_direction():
    md = summaries.mechanism_summary(*mechanism())
    check_tables(md)
    lines = md.splitlines()
    assert lines[0] == "## " + render("mechanism.heading", model="toy")
    for mode, f, sigma, state in ((0, "20", "-0.1", "mechanism.decaying"), (1, "35", "0.3", "mechanism.growing")):
        assert "### " + render("mechanism.mode", mode=mode, frequency=f, sigma=sigma, state=render(state)) in lines
    entries = [t for t in md_tables(md) if len(t[0]) == 6]
    params = [t for t in md_tables(md) if len(t[0]) == 5]
    assert [r[1] for r in entries[0][1:]] == ["D[x, x]", "K+N[x, x]", "K+N[x, y]"]
    assert entries[0][1][4:] == ["-0.05", render("mechanism.lowers")]
    assert entries[0][3][3] == "2e+05 N/m"  # the transposed entry of an off-diagonal stiffness term
    assert [r[1] for r in entries[1][1:]] == ["K+N[x, y]", "D[y, y]", "D[x, x]"]
    assert entries[1][1][4:] == ["+0.4", render("mechanism.raises")]
    # omega1 (NaN) is skipped, not ranked
    assert [r[1] for r in params[0][1:]] == ["`d1x`", "`m1`", "`kby`"]
    assert params[0][1][2:] == ["400 N s/m", "-0.05", render("mechanism.stabilises")]
    assert params[0][2][4] == render("mechanism.destabilises")
    assert [r[1] for r in params[1][1:]] == ["`kby`", "`m1`", "`d1x`"]
    assert params[1][3][4] == render("mechanism.no_effect")
    assert lines[2] == render("mechanism.intro") + render("mechanism.not_perturbed", parameters="`omega1`") + render(
        "mechanism.point", validity=render("validity.unknown")
    )


def test_mechanism_summary_flags_nearly_coinciding_modes_and_refuses_mismatched_points():
    md = summaries.mechanism_summary(*mechanism(freqs=(16.2522, 16.2541), sigma=(-9.85, 9.81)))
    assert md.splitlines()[2].endswith(
        render("mechanism.close_modes", a=0, b=1, percent="0.1") + render("mechanism.point", validity=render("validity.unknown"))
    )
    contrib, _ = mechanism()
    _, other = mechanism(sigma=(-0.1, 0.31))
    with pytest.raises(ValueError, match="not of the same parameter point"):
        summaries.mechanism_summary(contrib, other)


def test_verification_summary_lists_the_rows_whose_premises_fail_along_the_run():
    rows = [{"case": "a"}, {"case": "b", "premises_hold": 0, "first_premise_failure_s": 0.125, "failed_premises": "contact"}]
    md = summaries.verification_summary(table(rows))
    failing = render(
        "verification.premises_row",
        model="two-roller",
        case="b",
        mode=0,
        frequency="30",
        sigma="-0.01",
        failed="contact",
        time="0.125",
    )
    assert render("verification.premises_some_fail", hold=1, rows=2) in md and failing in md
    assert render("verification.premises_all_hold", rows=1) in summaries.verification_summary(table(rows[:1]))
    bare = table(rows).drop_vars(["premises_hold", "first_premise_failure_s", "failed_premises"])
    assert render("verification.premises_not_stored") in summaries.verification_summary(bare)


def test_beyond_summary_says_which_premise_fails_first_in_each_run():
    md = summaries.beyond_summary(beyond())
    check_tables(md)
    assert row_of(md, "0.001")[-1] == render("beyond.premises_hold")
    assert row_of(md, "10")[-1] == render("beyond.premises_fail", failed="contact, stick_zone_friction", time="0.2")
    bare = beyond().drop_vars(["premises_hold", "first_premise_failure_s", "failed_premises"])
    assert row_of(summaries.beyond_summary(bare), "10")[-1] == render("beyond.premises_unknown")
