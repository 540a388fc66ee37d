"""calstudy.pipeline.config: merging, the schema as the only source of defaults, cross-key checks, parse cost."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from calstudy.pipeline import settings
from calstudy.pipeline.config import SCHEMA, ConfigError, check_config, load_config, merge, plan, validate
from calstudy.pipeline.run import add_run_parser, run_step

REPO = Path(__file__).resolve().parents[2]
DEFAULT = REPO / "config" / "config.yaml"
CI = REPO / "config" / "ci.yaml"


def _overlay(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "overlay.yaml"
    path.write_text(text)
    return path


def test_merge_merges_mappings_and_replaces_lists():
    config = {"a": {"x": 1, "y": [1, 2]}, "b": [1]}
    merge(config, {"a": {"y": [3], "z": {"q": 1}}, "b": [2, 3]})
    assert config == {"a": {"x": 1, "y": [3], "z": {"q": 1}}, "b": [2, 3]}


def test_the_workflow_schema_path_is_the_package_schema():
    assert (REPO / "workflow" / "schemas" / "config.schema.yaml").resolve() == SCHEMA.resolve()


def test_defaults_come_from_the_schema():
    schema = yaml.safe_load(SCHEMA.read_text())
    config = validate(
        {
            "sweeps": yaml.safe_load(DEFAULT.read_text())["sweeps"],
            "figures": {"figure6": "damping", "figure7": "damping", "figure8": "bedding"},
        }
    )
    verification = schema["properties"]["verification"]["properties"]
    for key in ("periods", "refinements", "recordings", "sweep_ends", "models"):
        assert config["verification"][key] == verification[key]["default"], key
    assert config["chunks"] == schema["properties"]["chunks"]["default"]
    beyond_case = schema["properties"]["beyond"]["properties"]["cases"]["additionalProperties"]["properties"]
    (case,) = config["beyond"]["cases"].values()
    for key in ("duration", "amplitude_ratios", "steps_per_period", "parameters"):
        assert case[key] == beyond_case[key]["default"], key
    assert (
        config["figures"]["side_panel_above_hz"]
        == schema["properties"]["figures"]["properties"]["side_panel_above_hz"]["default"]
    )


def test_ci_config_loads_like_the_workflow_and_gives_the_verification_cases():
    config = load_config([DEFAULT, CI])
    p = plan(config)
    assert set(p.sweeps) == set(config["sweeps"])
    assert p.sweeps["damping"].shape == (config["sweeps"]["damping"]["axes"][0]["num"],)
    cases = p.verification_cases["two-roller"]
    assert cases["nominal"] == config["models"].get("two-roller", {})
    assert cases["undamped"]["d1x"] == 0.0
    s = settings.verify(config, "two-roller", p)
    assert s["cases"] == cases and s["periods"] == config["verification"]["periods"]


def test_sweep_ends_are_the_full_grid_ends():
    """The verification cases at sweep ends come from the corners; they equal the full grid's first and last points."""
    import numpy as np

    from calstudy.studies.sweep import sweep_spec_from_config

    config = load_config([DEFAULT, CI, *[]])
    config["verification"]["sweep_ends"] = True
    cases = plan(config).verification_cases["two-roller"]
    for name in ("damping", "damping_log", "bedding"):
        entry = config["sweeps"][name]
        spec = sweep_spec_from_config(name, entry, base=config["models"].get(entry["model"], {}))
        values = spec.axes[0].values
        for end, value in (("start", values[0]), ("end", values[-1])):
            expected = spec.parameters_at([value]).as_floats()
            got = cases[f"{name}_{end}"]
            assert got.keys() == expected.keys()
            assert all(np.float64(got[k]) == np.float64(expected[k]) for k in got), (name, end)


@pytest.mark.parametrize(
    ("text", "needles"),
    [
        ("figures: {figure7: nope}\n", ["config.figures.figure7 = 'nope' is not allowed", "no such sweep"]),
        ("figures: {figure7: damping_bedding}\n", ["config.figures.figure7 = 'damping_bedding'", "needs a sweep with 1 axis"]),
        ("claims: {unstable_mode_band_hz: [35.0, 25.0]}\n", ["config.claims.unstable_mode_band_hz", "low < high"]),
        (
            "beyond: {cases: {x: {model: two-roller, amplitude_ratios: [1.0, 0.5]}}}\n",
            ["config.beyond.cases.x.amplitude_ratios", "must increase"],
        ),
        ("verification: {cases: {two-roller: {bad: {kby: -1.0}}}}\n", ["config.verification.cases.two-roller.bad", "kby"]),
        ("models: {two-roller: {m1: -1.0}}\n", ["config.models.two-roller.m1"]),
        ("scan: {samples: 0}\n", ["config.scan.samples = 0 is not allowed"]),
        ("scan: {colour: red}\n", ["config.scan.colour = 'red' is not allowed: unknown key"]),
        ("chunks: 1e3\n", ["config.chunks = '1e3' is not allowed", "write 1.2e+12"]),
        (  # a corner of the grid
            "sweeps:\n  bedding:\n    axes:\n"
            "      - {name: kby_scale, keys: [kby], relative: true, start: 0.0, stop: 4.0, num: 5}\n",
            ["sweeps.bedding", "kby = 0.0", "must be > 0"],
        ),
    ],
)
def test_invalid_configs_are_refused_naming_key_value_and_rule(tmp_path, text, needles):
    with pytest.raises(ConfigError) as info:
        load_config([DEFAULT, CI, _overlay(tmp_path, text)])
    for needle in needles:
        assert needle in str(info.value), (needle, str(info.value))


BIG = (
    "sweeps:\n  big:\n    model: two-roller\n    axes:\n"
    "      - {name: d_scale, keys: [d1x, d1y, d2x, d2y], relative: true, spacing: log, start: 1.0e-4, stop: 10.0, num: 1000}\n"
    "      - {name: kby_scale, keys: [kby], relative: true, spacing: log, start: 0.1, stop: 10.0, num: 1000}\n"
)


def test_parse_cost_does_not_grow_with_the_grid(tmp_path):
    """Checking a 10^6-point sweep costs no more than a 4-point one (only its corners are evaluated)."""
    config = load_config([DEFAULT, CI])
    small = merge(yaml.safe_load(BIG.replace("num: 1000", "num: 2")), {})
    big = yaml.safe_load(BIG)
    timings = {}
    for label, overlay in (("small", small), ("big", big)):
        c = merge(load_config([DEFAULT, CI]), overlay)
        start = time.perf_counter()
        p = check_config(c)
        timings[label] = time.perf_counter() - start
    assert p.sweeps["big"].shape == (1000, 1000) and p.sweeps["big"].points == 10**6
    assert p.chunk_count(c, "big") == config["chunks"]
    assert timings["big"] < 3 * timings["small"] + 0.5, timings


def test_an_interior_bad_point_passes_the_parse_and_stops_the_grid_job_before_writing(tmp_path):
    """slip1 = 0 (sticking point at the nip exit) only at the middle point: the corners pass, the grid step refuses."""
    import argparse

    overlay = _overlay(
        tmp_path,
        "sweeps:\n  slip_upper:\n    axes:\n      - {name: slip1_value, keys: [slip1], start: -5.0e-4, stop: 5.0e-4, num: 3}\n",
    )
    files = [str(DEFAULT), str(CI), str(overlay)]
    config = load_config(files)  # parse-time check passes
    assert plan(config).sweeps["slip_upper"].shape == (3,)
    parser = argparse.ArgumentParser()
    add_run_parser(parser.add_subparsers(dest="command"))
    out = tmp_path / "grid.nc"
    args = parser.parse_args(
        ["run", "grid", *[a for f in files for a in ("--configfile", f)], "--sweep", "slip_upper", "--output", str(out)]
    )
    with pytest.raises(ValueError, match=r"sweeps\.slip_upper\.axes\[0\]\.start/stop: slip1 = .* is not allowed: .*nip exit"):
        run_step(args)
    assert not out.exists()
