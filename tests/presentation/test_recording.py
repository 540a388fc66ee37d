"""Tests of calstudy.presentation.recording (write_recording, RecordingWriter): what is read back from the .rrd equals
the trajectory dataset.

The parts on their own: tests/presentation/test_decimation.py, test_rerun_columns.py, test_recording_entities.py,
test_recording_names.py; the trajectory format: tests/data/test_trajectory.py.
"""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from calstudy import __version__
from calstudy.presentation import recording, recording_writer
from calstudy.presentation.recording import TrajectoryFormatError, recording_id, write_recording
from tests.presentation.test_scene import synthetic_trajectory

RERUN = Path(sys.executable).with_name("rerun")


@pytest.fixture(autouse=True)
def _strict_rerun():
    before = rr.strict_mode()
    rr.set_strict_mode(True)
    yield
    rr.set_strict_mode(before)


def _read(path: Path) -> tuple[dict[str, dict[str, list]], dict[str, dict[str, list]]]:
    """Temporal and static columns per entity: ``{entity: {column: [row values...]}}``, temporal rows in time order."""
    temporal: dict[str, dict[str, list]] = {}
    static: dict[str, dict[str, list]] = {}
    for chunk in RrdReader(path).store().stream():
        batch = chunk.to_record_batch()
        entity = str(chunk.entity_path).lstrip("/")
        names = [n for n in batch.schema.names if n != "rerun.controls.RowId"]
        target = temporal if "sim_time" in names else static
        cols = target.setdefault(entity, {})
        for n in names:
            col = batch.column(n)
            if n == "sim_time":
                cols.setdefault(n, []).extend(col.cast(pa.int64()).to_pylist())
            else:
                cols.setdefault(n, []).extend(col.to_pylist())
    for cols in temporal.values():
        order = np.argsort(cols["sim_time"], kind="stable")
        for n in cols:
            cols[n] = [cols[n][i] for i in order]
    return temporal, static


def _one(static, entity: str, component: str):
    """The single value of a static component (Rerun stores each row as a list)."""
    (row,) = static[entity][component]
    (value,) = row
    return value


def _scalars(temporal, entity: str) -> np.ndarray:
    return np.array(temporal[entity]["Scalars:scalars"], dtype=float)


def _assert_draws(temporal, entity: str, t_ns: np.ndarray, values: np.ndarray) -> None:
    """The entity's rows are samples ``(t_ns, values)`` bit for bit, and the lines between them pass through every sample."""
    times = np.array(temporal[entity]["sim_time"], dtype=np.int64)
    index = np.searchsorted(t_ns, times)
    assert np.array_equal(t_ns[index], times) and index[0] == 0 and index[-1] == len(t_ns) - 1
    logged = _scalars(temporal, entity)
    np.testing.assert_array_equal(logged, values[index])
    for j in range(values.shape[1]):  # a dropped sample lies inside a run of equal values: interpolation is exact
        np.testing.assert_array_equal(np.interp(t_ns.astype(float), times.astype(float), logged[:, j]), values[:, j])


def _frames(ds, temporal, entity: str = "rollers/circles") -> np.ndarray:
    """Dataset sample index of each 2D frame (frames are drawn at dataset samples, fewer than all of them)."""
    t_ns = np.round(ds["time"].values * 1e9).astype(np.int64)
    frames = np.array(temporal[entity]["sim_time"], dtype=np.int64)
    index = np.searchsorted(t_ns, frames)
    assert np.array_equal(t_ns[index], frames), "a 2D frame at a time that is not a sample of the dataset"
    return index


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    """A two-roller trajectory that lifts off the paper for part of the time, and its recording."""
    rr.set_strict_mode(True)
    ds = synthetic_trajectory(amplitude=250e-6, duration=0.06, growth=-1.0)
    assert 0 < int(ds["in_contact"].sum()) < ds.sizes["time"], "the fixture needs contact and lift-off"
    path = tmp_path_factory.mktemp("rrd") / "two-roller.rrd"
    factor = write_recording(ds, path)
    temporal, static = _read(path)
    return ds, path, factor, temporal, static


def test_time_series_are_the_datasets_values_bit_for_bit_at_the_right_times(written):
    # Rerun stores scalars as float64 and duration times as int64 nanoseconds.
    ds, _, _, temporal, _ = written
    t_ns = np.round(ds["time"].values * 1e9).astype(np.int64)
    for var in ("q", "qdot"):
        assert temporal[var]["sim_time"] == t_ns.tolist()
        np.testing.assert_array_equal(_scalars(temporal, var), ds[var].transpose("time", "dof").values)
    # one entity, one series per degree of freedom (zero while lifted off: a run of equal values)
    _assert_draws(temporal, "nip_force", t_ns, ds["nip_force"].transpose("time", "dof").values)
    # s_stick/s_hat: at the times it exists only (NaN in the dataset where a roller is lifted off); inside a
    # run of equal values only the run's ends are logged, and the line drawn through them is the dataset's
    frac = ds["s_stick_fraction"].transpose("time", "roller").values
    assert np.isnan(frac).any() and np.isfinite(frac).any()
    for i, roller in enumerate(ds["roller"].values):
        present = np.isfinite(frac[:, i])
        _assert_draws(temporal, f"regime/s_stick_fraction/{roller}", t_ns[present], frac[present, i : i + 1])
    assert not any(np.isnan(_scalars(temporal, e)).any() for e in temporal if "Scalars:scalars" in temporal[e])
    # contact: logged where it changes (and at the end); the step function it draws (StepAfter) is the dataset's
    contact_times = np.array(temporal["regime/in_contact"]["sim_time"])
    drawn = _scalars(temporal, "regime/in_contact")[np.searchsorted(contact_times, t_ns, side="right") - 1, 0]
    np.testing.assert_array_equal(drawn, ds["in_contact"].values)
    assert contact_times[0] == t_ns[0] and contact_times[-1] == t_ns[-1] and len(contact_times) < len(t_ns)
    geometry = np.column_stack([ds["h_min"].values, ds["s_hat"].values])
    _assert_draws(temporal, "nip_geometry", t_ns, geometry)
    # Times to within half a nanosecond of the dataset's.
    assert np.max(np.abs(np.array(temporal["q"]["sim_time"]) * 1e-9 - ds["time"].values)) <= 0.5e-9


def test_series_are_named_after_the_degrees_of_freedom(written):
    ds, _, _, _, static = written
    names = static["q"]["SeriesLines:names"][0]
    assert names == [str(d) for d in ds["dof"].values]
    assert static["nip_force"]["SeriesLines:names"][0] == [f"Q_{d}" for d in ds["dof"].values]


def test_roller_circles_are_drawn_at_the_exaggerated_centres(written):
    # The brief's drawing frame, written out here independently; Rerun's 2D y points down.
    ds, _, factor, temporal, static = written
    p = json.loads(ds.attrs["parameters"])
    q = ds["q"].values
    upper = np.stack([factor * q[:, 0], p["r1"] + p["h0"] / 2 + factor * q[:, 1]], axis=-1)
    lower = np.stack([factor * q[:, 2], -(p["r2"] + p["h0"] / 2) - factor * q[:, 3]], axis=-1)
    expected = np.stack([upper, lower], axis=1) * [1.0, -1.0]
    centres = np.array(temporal["rollers/circles"]["Ellipses2D:centers"], dtype=float)
    frames = _frames(ds, temporal)
    np.testing.assert_allclose(centres, expected[frames], rtol=2**-23, atol=1e-9)  # float32 positions
    # at most SCENE_RATE frames per second of simulation time (the first sample of each 1/SCENE_RATE slot)
    slots = np.floor(ds["time"].values[frames] * recording.SCENE_RATE)
    assert np.all(np.diff(slots) >= 1) and len(frames) == len(np.unique(np.floor(ds["time"].values * recording.SCENE_RATE)))
    half = np.array(static["rollers/circles"]["Ellipses2D:half_sizes"][0], dtype=float)
    np.testing.assert_allclose(half, [[p["r1"]] * 2, [p["r2"]] * 2], rtol=2**-23)


def test_exaggeration_and_versions_are_stated_in_the_recording(written):
    ds, _, factor, _, static = written
    p = json.loads(ds.attrs["parameters"])
    largest = np.max(np.hypot(ds["q"].values[:, 0::2], ds["q"].values[:, 1::2]))
    assert 0.045 * p["r1"] <= factor * largest <= 0.05 * p["r1"] * (1 + 1e-9)  # r1 < r2
    assert f"rollers (displacements × {factor:g})" in _view_names(written[1])
    props = "__properties/calstudy"
    assert _one(static, props, "exaggeration") == factor
    assert _one(static, props, "calstudy_version") == __version__
    # model, case and mode are the recording's name, the rerun-sdk version is the file's store version
    assert _one(static, "__properties", "RecordingInfo:name") == f"two-roller/{ds.attrs['case']}/{ds.attrs['mode']}"
    assert "model" not in static[props] and "rerun_sdk_version" not in static[props]


def test_nip_view_shows_the_paper_leaving_with_h_min(written):
    # The drawn outline's downstream end is h_min apart (stretched by the thickness scale stated in the text).
    ds, _, _, temporal, static = written
    # nip/lines holds, per frame, the strips paper outline, roller surfaces, nip entry, narrowest point.
    scale = _one(static, "__properties/calstudy", "thickness_scale")
    assert static["nip/lines"]["LineStrips2D:labels"][0] == ["paper", "upper", "lower", "nip entry", "narrowest point"]
    rows = temporal["nip/lines"]["LineStrips2D:strips"]
    for row, i in zip(rows, _frames(ds, temporal, "nip/lines"), strict=True):
        assert len(row) == 5
        outline = np.array(row[0], dtype=float)
        n = (len(outline) - 1) // 2
        # Downstream ends of the upper face (index n - 1) and of the lower face (index n, listed backwards);
        # Rerun's y points down, so the lower face has the larger y.
        gap = (outline[n, 1] - outline[n - 1, 1]) / scale
        expected = float(ds["h_min"][i]) if ds["in_contact"][i] else json.loads(ds.attrs["parameters"])["h1"]
        assert gap == pytest.approx(expected, rel=1e-5, abs=1e-9)


def test_rerun_rrd_verify_accepts_the_file(written):
    _, path, _, _, _ = written
    out = subprocess.run(
        [str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True, env={**os.environ, "CI": "1"}, timeout=120
    )
    assert out.returncode == 0, out.stderr


def _blueprint_rows(path: Path) -> dict[str, list]:
    """Every blueprint component: ``{column: [row values...]}``."""
    reader = RrdReader(path)
    (bp,) = reader.blueprints()
    out: dict[str, list] = {}
    for chunk in reader.store(store=bp).stream():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            out.setdefault(name, []).extend(batch.column(name).to_pylist())
    return out


def _view_names(path: Path) -> list[str]:
    return [v for row in _blueprint_rows(path)["ViewBlueprint:display_name"] for v in row]


def test_one_series_at_a_time_in_the_nip_force_and_geometry_views(written):
    # The views of one entity of several series show one of them (the steady part of a nip force dwarfs
    # the others' dynamic parts): a view default hides the rest, the legend shows them on a click.
    ds, path, _, _, _ = written
    masks = sorted(tuple(row) for row in _blueprint_rows(path)["SeriesLines:visible_series"])
    assert masks == sorted([(True,) + (False,) * (ds.sizes["dof"] - 1), (True, False)])


def test_blueprint_is_embedded_with_2d_and_time_series_views(written):
    _, path, _, _, _ = written
    reader = RrdReader(path)
    (bp,) = reader.blueprints()
    kinds, timelines, bounds = set(), set(), 0
    for chunk in reader.store(store=bp).stream():
        batch = chunk.to_record_batch()
        if "ViewBlueprint:class_identifier" in batch.schema.names:
            kinds.update(v for row in batch.column("ViewBlueprint:class_identifier").to_pylist() for v in row)
        if "TimePanelBlueprint:timeline" in batch.schema.names:
            timelines.update(v for row in batch.column("TimePanelBlueprint:timeline").to_pylist() for v in row)
        bounds += "VisualBounds2D:range" in batch.schema.names
    assert {"2D", "TimeSeries"} <= kinds
    assert bounds == 2
    assert "sim_time" in timelines


def test_recording_id_is_deterministic_from_model_case_and_mode(written):
    ds, path, _, _, _ = written
    (entry,) = RrdReader(path).recordings()
    assert entry.recording_id == recording_id(ds)
    again = synthetic_trajectory(duration=0.01)
    assert recording_id(again) == recording_id(ds)  # same model, case, mode; other data
    assert recording_id(again.assign_attrs(variant="half-step")) != recording_id(ds)  # another run of the same mode
    again.attrs["mode"] = 3
    assert recording_id(again) != recording_id(ds)


def test_a_simulated_trajectory_is_recorded(tmp_path):
    # The producer's own format (calstudy.studies.simulation), not this module's synthetic copy.
    from calstudy.numerics.eigen import eigenanalysis
    from calstudy.numerics.linearization import linearize
    from calstudy.physics.models import get_model
    from calstudy.studies.simulation import modal_run, simulate

    model = get_model("two-roller")
    p = model.parameters()
    eig = eigenanalysis(linearize(model, p))
    (ds,) = simulate(model, [modal_run(model, p, eig, mode=2, amplitude=1e-6, case="nominal")], n_steps=30)
    path = tmp_path / "sim.rrd"
    factor = write_recording(ds, path)
    temporal, static = _read(path)
    np.testing.assert_array_equal(_scalars(temporal, "q"), ds["q"].transpose("time", "dof").values)
    t_ns = np.round(ds["time"].values * 1e9).astype(np.int64)
    for i, roller in enumerate(ds["roller"].values):
        frac = ds["s_stick_fraction"].transpose("time", "roller").values[:, i : i + 1]
        _assert_draws(temporal, f"regime/s_stick_fraction/{roller}", t_ns, frac)
    assert _one(static, "__properties/calstudy", "exaggeration") == factor
    (entry,) = RrdReader(path).recordings()
    assert entry.recording_id == recording_id(ds)


def test_stick_model_has_no_sticking_points_and_explicit_exaggeration_is_returned(tmp_path):
    ds = synthetic_trajectory("two-roller-stick", duration=0.02)
    assert np.all(np.isnan(ds["s_stick_fraction"].values))
    path = tmp_path / "stick.rrd"
    assert write_recording(ds, path, exaggeration=1234.0) == 1234.0
    temporal, _ = _read(path)
    assert not any(e.startswith("regime/s_stick_fraction") for e in temporal)
    assert not any(e.startswith("nip/sticking") for e in temporal)
    assert "rollers (displacements × 1234)" in _view_names(path)


def test_single_roller_recording(tmp_path):
    ds = synthetic_trajectory("single-slip", duration=0.02, frequency=17.3)
    path = tmp_path / "single.rrd"
    factor = write_recording(ds, path)
    temporal, _ = _read(path)
    np.testing.assert_array_equal(_scalars(temporal, "q"), ds["q"].values)
    p = json.loads(ds.attrs["parameters"])
    centres = np.array(temporal["rollers/circles"]["Ellipses2D:centers"], dtype=float)[:, 0, :]
    q = ds["q"].values[_frames(ds, temporal)]
    expected = np.stack([factor * q[:, 0], -(p["r"] + p["h0"] + factor * q[:, 1])], axis=-1)
    np.testing.assert_allclose(centres, expected, rtol=2**-23, atol=1e-9)


def test_scene_every_thins_out_the_2d_views_only(tmp_path):
    ds = synthetic_trajectory(duration=0.02)
    path = tmp_path / "thin.rrd"
    write_recording(ds, path, scene_every=4, scene_rate=None)  # without the frame-rate cap: every 4th sample
    temporal, _ = _read(path)
    assert len(temporal["q"]["sim_time"]) == ds.sizes["time"]
    assert temporal["rollers/circles"]["sim_time"] == temporal["q"]["sim_time"][::4]
    assert temporal["nip/lines"]["sim_time"] == temporal["q"]["sim_time"][::4]
    with pytest.raises(ValueError, match="scene_every"):
        write_recording(ds, tmp_path / "bad.rrd", scene_every=0)


def test_missing_variable_is_named_and_leaves_no_file(tmp_path):
    ds = synthetic_trajectory(duration=0.01).drop_vars("q")
    path = tmp_path / "out" / "missing.rrd"
    with pytest.raises(TrajectoryFormatError, match="'q'"):
        write_recording(ds, path)
    assert not path.exists()
    assert not path.parent.exists() or not any(path.parent.iterdir())


@pytest.mark.parametrize(
    ("edit", "named"),
    [
        (lambda ds: ds.assign_attrs(parameters="{not json"), "parameters"),
        (lambda ds: ds.drop_attrs(deep=False), "model"),
        (lambda ds: ds.assign_coords(dof=["a", "b", "c", "d"]), "dof"),
        (lambda ds: ds.isel(time=[1, 0, 2]), "time"),
    ],
)
def test_malformed_trajectories_are_refused_by_name(tmp_path, edit, named):
    ds = edit(synthetic_trajectory(duration=0.01))
    with pytest.raises(TrajectoryFormatError, match=named):
        write_recording(ds, tmp_path / "bad.rrd")
    assert not any(tmp_path.iterdir())


def test_failure_while_logging_leaves_no_file_and_keeps_an_existing_one(tmp_path, monkeypatch):
    ds = synthetic_trajectory(duration=0.01)
    path = tmp_path / "run.rrd"
    write_recording(ds, path)
    before = path.read_bytes()

    def boom(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(recording_writer, "log_frames", boom)
    with pytest.raises(RuntimeError, match="disk full"):
        write_recording(ds, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["run.rrd"]


def _write_in_child(path: str) -> None:  # runs in a forked process
    write_recording(synthetic_trajectory(duration=0.02), path)


def test_a_forked_worker_leaves_a_complete_file(tmp_path):
    # Snakemake and process pools write from child processes; the footer must be there when the child exits.
    import multiprocessing

    path = tmp_path / "forked.rrd"
    child = multiprocessing.get_context("fork").Process(target=_write_in_child, args=(str(path),))
    child.start()
    child.join(60)
    if child.is_alive():  # never leave a hung child behind
        child.kill()
        child.join()
    assert child.exitcode == 0
    out = subprocess.run(
        [str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True, env={**os.environ, "CI": "1"}, timeout=120
    )
    assert out.returncode == 0, out.stderr
    assert RrdReader(path).store().summary()  # has a manifest (footer)


def test_rewriting_the_same_trajectory_gives_the_same_recording(tmp_path):
    # No wall-clock content: two writes compare equal (log_time aside); a changed value does not.
    # (`rrd compare` tolerates float differences of ~1e-12 relative; bit-exactness is checked above.)
    ds = synthetic_trajectory(duration=0.02)
    a, b, c = tmp_path / "a.rrd", tmp_path / "b.rrd", tmp_path / "c.rrd"
    write_recording(ds, a)
    write_recording(ds, b)
    changed = ds.copy(deep=True)
    changed["qdot"][3, 1] = changed["qdot"][3, 1] * (1 + 1e-6)
    write_recording(changed, c)

    def compare(x, y):
        cmd = [str(RERUN), "rrd", "compare", "--unordered", str(x), str(y)]
        return subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "CI": "1"}, timeout=120).returncode

    assert compare(a, b) == 0
    assert compare(a, c) == 1


def _rrd_compare(x: Path, y: Path) -> subprocess.CompletedProcess[str]:
    cmd = [str(RERUN), "rrd", "compare", "--unordered", str(x), str(y)]
    return subprocess.run(cmd, capture_output=True, text=True, env={**os.environ, "CI": "1"}, timeout=120)


def test_rrd_compare_accepts_a_recording_with_lift_off_against_itself(written, tmp_path):
    """Where a quantity does not exist (s_stick/s_hat while lifted off) nothing is logged: no NaN to differ from itself."""
    ds, path, _, _, _ = written
    assert np.isnan(ds["s_stick_fraction"].values).any()
    out = _rrd_compare(path, path)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    again = tmp_path / "again.rrd"
    write_recording(ds, again)
    assert _rrd_compare(path, again).returncode == 0


def test_long_run_is_decimated_to_samples_holding_each_display_bins_extremes(tmp_path):
    ds = synthetic_trajectory(duration=2.0, rate=2000.0, growth=0.5)  # 4001 samples
    path = tmp_path / "long.rrd"
    write_recording(ds, path, series_bins=100)
    temporal, _ = _read(path)
    t = ds["time"].values
    t_ns = np.round(t * 1e9).astype(np.int64)
    width = (t[-1] - t[0]) / 100
    for var in ("q", "qdot"):
        times = np.array(temporal[var]["sim_time"])
        index = np.searchsorted(t_ns, times)
        assert np.array_equal(t_ns[index], times)  # every row is a sample of the dataset, at its time
        values = ds[var].transpose("time", "dof").values
        np.testing.assert_array_equal(_scalars(temporal, var), values[index])  # bit for bit
        assert len(times) <= 2 * 4 * 100 < ds.sizes["time"]
        bins, kept_bins = np.floor(t / width), np.floor(t[index] / width)
        for b in np.unique(bins):
            sel, kept = values[bins == b], values[index][kept_bins == b]
            np.testing.assert_array_equal(kept.max(axis=0), sel.max(axis=0))
            np.testing.assert_array_equal(kept.min(axis=0), sel.min(axis=0))
    # the 2D views: at most SCENE_RATE frames per second of simulation time
    assert len(temporal["rollers/circles"]["sim_time"]) <= recording.SCENE_RATE * t[-1] + 1


def test_a_run_written_in_blocks_records_the_same_as_written_at_once(tmp_path):
    # The display bins and the frame slots are fixed in simulation time, and a bin left open by one
    # block waits for the next: cutting the run into blocks changes nothing recorded.
    ds = synthetic_trajectory(duration=1.0, rate=2000.0, growth=0.5)
    once = tmp_path / "once.rrd"
    factor = write_recording(ds, once, series_bins=50)
    blocks = tmp_path / "blocks.rrd"
    cuts = [0, 1, 7, 333, 334, 1500, ds.sizes["time"]]
    scale = _one(_read(once)[1], "__properties/calstudy", "thickness_scale")
    with recording.RecordingWriter(
        rr.FileSink(str(blocks)), duration=float(ds["time"][-1]), series_bins=50, exaggeration=factor, thickness_scale=scale
    ) as writer:
        for a, b in itertools.pairwise(cuts):
            writer.write_block(ds.isel(time=slice(a, b)), last=b == cuts[-1])
    assert writer.blocks == len(cuts) - 1
    a_temporal, _ = _read(once)
    b_temporal, _ = _read(blocks)
    assert a_temporal.keys() == b_temporal.keys()
    for entity, cols in a_temporal.items():
        if entity == "regime/in_contact":  # also logged at each block's end: the same step function
            continue
        for name, values in cols.items():
            assert b_temporal[entity][name] == values, (entity, name)


def test_line_strip_chunks_stay_short(tmp_path):
    # `rerun rrd verify` takes a time that grows with the square of a line-strip chunk's rows
    # (docs/recordings.md): no 2D chunk holds more than CHUNK_ROWS frames.
    ds = synthetic_trajectory(duration=2.0, rate=2000.0)
    path = tmp_path / "chunks.rrd"
    write_recording(ds, path, scene_rate=None)
    rows = {}
    for chunk in RrdReader(path).store().stream():
        entity = str(chunk.entity_path)
        if entity.startswith(("/rollers", "/nip/")):
            rows.setdefault(entity, []).append(chunk.to_record_batch().num_rows)
    assert max(rows["/nip/lines"]) == recording.CHUNK_ROWS
    assert sum(rows["/nip/lines"]) == ds.sizes["time"] + 1  # + the static style row
    assert all(max(r) <= recording.CHUNK_ROWS for r in rows.values())


def test_writer_options_are_checked_by_name(tmp_path):
    for key, value in (("series_bins", 0), ("scene_every", 1.5), ("duration", -1.0), ("scene_rate", float("nan"))):
        with pytest.raises(ValueError, match=key):
            recording.RecordingWriter(rr.FileSink(str(tmp_path / "x.rrd")), **{"duration": 1.0, key: value})
    ds = synthetic_trajectory(duration=0.02)
    with recording.RecordingWriter(rr.FileSink(str(tmp_path / "y.rrd")), duration=0.02) as writer:
        writer.write_block(ds.isel(time=slice(0, 10)))
        with pytest.raises(TrajectoryFormatError, match="previous block"):
            writer.write_block(ds.isel(time=slice(5, 20)))


# -- check recordings: a convergence-check run's recording holds its time series, not the 2D scene ------------


def _as_run(ds, variant: str):
    """``ds`` labelled as the pipeline labels a run of the verification (``variant``, ``run_id``)."""
    a = ds.attrs
    return ds.assign_attrs(variant=variant, run_id=f"{a['model']}__{a['case']}__mode{a['mode']}__{variant}")


@pytest.fixture(scope="module")
def check_and_reference(tmp_path_factory, written):
    """The same lift-off trajectory written as a half-step check run, as a reference run and with its role unlabelled."""
    ds = written[0]
    folder = tmp_path_factory.mktemp("check")
    out = {}
    for name, labelled in (("check", _as_run(ds, "half-step")), ("reference", _as_run(ds, "reference")), ("plain", ds)):
        path = folder / f"{name}.rrd"
        write_recording(labelled, path)
        out[name] = (path, *_read(path))
    return ds, out


def _blueprint_kinds(path: Path) -> list[str]:
    return [v for row in _blueprint_rows(path).get("ViewBlueprint:class_identifier", []) for v in row]


def test_a_check_recording_holds_no_2d_entity_and_no_2d_view(check_and_reference):
    _, out = check_and_reference
    path, temporal, static = out["check"]
    assert not [e for e in (*temporal, *static) if e.startswith(("rollers", "nip/"))]
    assert set(_blueprint_kinds(path)) == {"TimeSeries"} and len(_blueprint_kinds(path)) == 3  # q, q̇, regime
    assert "VisualBounds2D:range" not in _blueprint_rows(path)
    props = static["__properties/calstudy"]
    assert "exaggeration" not in props and "thickness_scale" not in props  # nothing is drawn exaggerated
    verify = subprocess.run([str(RERUN), "rrd", "verify", str(path)], capture_output=True, text=True,
                            env={**os.environ, "CI": "1"}, timeout=120)
    assert verify.returncode == 0, verify.stderr


def test_a_check_recording_names_its_variant_and_the_reference_recording(check_and_reference):
    ds, out = check_and_reference
    path, _, static = out["check"]
    a = ds.attrs
    reference = f"{a['model']}__{a['case']}__mode{a['mode']}__reference.rrd"
    assert _one(static, "__properties/calstudy", "reference_recording") == reference
    assert _one(static, "__properties/calstudy", "variant") == "half-step"
    (title,) = [name for name in _view_names(path) if name.startswith("displacement q")]
    assert reference in title and "half-step" in title
    assert _one(static, "__properties", "RecordingInfo:name").endswith("/half-step")
    (entry,) = RrdReader(path).recordings()
    assert entry.recording_id == recording_id(_as_run(ds, "half-step")) != recording_id(ds)


def test_a_check_recording_holds_the_state_and_regime_series_of_a_full_recording(check_and_reference):
    # The same decimation as a reference recording: q, q̇ and the regime are the full recording's, row for row;
    # the nip forces and the nip geometry (derived from the state through the model) are left to the NetCDF.
    _, out = check_and_reference
    _, check, check_static = out["check"]
    _, full, full_static = out["reference"]
    series = {e: cols for e, cols in full.items() if not e.startswith(("rollers", "nip/", "nip_force", "nip_geometry"))}
    assert {"q", "qdot", "regime/in_contact"} <= set(series)
    assert "nip_force" in full and "nip_geometry" in full  # what the check recording leaves out is there in the full one
    assert set(series) == set(check)
    for entity, cols in series.items():
        assert check[entity] == cols, entity
    for entity in ("q", "qdot", "regime/in_contact"):
        assert check_static[entity] == full_static[entity], entity  # the same names, colours, aggregation
    assert "nip_force" not in check_static and "nip_geometry" not in check_static


def test_a_reference_recording_is_the_full_recording(check_and_reference, written):
    # variant "reference" and no variant at all: the full layout (2D and time series), the same entities and
    # values, the exaggeration and thickness scale stated; only the run's label differs.
    _, out = check_and_reference
    (ref_path, ref, ref_static), (plain_path, plain, plain_static) = out["reference"], out["plain"]
    assert ref == plain == written[3]
    assert {e: c for e, c in ref_static.items() if not e.startswith("__properties")} == {
        e: c for e, c in plain_static.items() if not e.startswith("__properties")
    }
    assert ref_static["__properties/calstudy"] == plain_static["__properties/calstudy"] == written[4]["__properties/calstudy"]
    assert {"rollers/circles", "nip/lines", "nip/sticking"} <= set(ref)
    assert sorted(_blueprint_kinds(ref_path)) == sorted(_blueprint_kinds(plain_path)) == ["2D", "2D", *["TimeSeries"] * 5]
    assert sorted(_view_names(ref_path)) == sorted(_view_names(plain_path)) == sorted(_view_names(written[1]))


def test_scene_option_overrides_the_role(tmp_path):
    ds = _as_run(synthetic_trajectory(duration=0.01), "half-amplitude")
    full, bare = tmp_path / "full.rrd", tmp_path / "bare.rrd"
    write_recording(ds, full, scene=True)
    write_recording(ds.assign_attrs(variant="reference"), bare, scene=False)
    assert "rollers/circles" in _read(full)[0] and "rollers/circles" not in _read(bare)[0]
    with pytest.raises(ValueError, match="scene = 1"):
        recording.RecordingWriter(duration=1.0, scene=1)
