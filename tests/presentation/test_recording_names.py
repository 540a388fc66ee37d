"""Tests of calstudy.presentation.recording_names: a recording's name, id and its reference recording's file name."""

from __future__ import annotations

import xarray as xr

from calstudy.presentation.recording_names import recording_id, reference_recording, run_name

RUN = xr.Dataset(attrs={"model": "two-roller", "case": "nominal", "mode": 2})


def test_the_name_is_the_run_and_a_non_reference_variant():
    assert run_name(RUN) == run_name(RUN.assign_attrs(variant="reference")) == "two-roller/nominal/2"
    assert run_name(RUN.assign_attrs(variant="half-amplitude")) == "two-roller/nominal/2/half-amplitude"


def test_the_id_follows_the_name_only():
    assert recording_id(RUN) == recording_id(RUN.assign_attrs(variant="reference", amplitude=1e-3))
    ids = {recording_id(RUN.assign_attrs(**change)) for change in ({}, {"mode": 1}, {"case": "x"}, {"variant": "half-step"})}
    assert len(ids) == 4


def test_reference_name_from_the_run_id():
    beyond = RUN.assign_attrs(variant="half-step", run_id="two-roller__nominal__beyond__mode2__A0.1__half-step")
    assert reference_recording(beyond) == "two-roller__nominal__beyond__mode2__A0.1__reference.rrd"
    # a run_id that is not "<reference's>__<variant>": the reference run named by model, case and mode
    assert reference_recording(RUN.assign_attrs(variant="half-step", run_id="x")) == "the reference run of two-roller/nominal/2"
    assert reference_recording(xr.Dataset()) == ""
