"""Every step declared once (issue 17): the rules, ``calstudy run`` and every output's history come from one declaration.

* Each step module's ``STEP`` names its module, matches the signature of its ``run``, and is run
  by a rule of the workflow; each rule names a declared step.
* A step's command line is made from its declaration and parsed back to the same values.
* A step writes only through :mod:`calstudy.pipeline.outputs` (atomic, with its command).
* Every output of the ci study names the command that writes it, and the history of one output of
  every rule reproduces it: its command, run on its own in a copy of the study, writes the same
  files (datasets value for value apart from ``history`` and ``wall_time_s``, every other file
  byte for byte, recordings equal under ``rerun rrd compare``). This is also the study's
  determinism check: a second process, given the same inputs, writes the same outputs.
"""

from __future__ import annotations

import ast
import contextlib
import functools
import inspect
import io
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from calstudy.pipeline import declaration
from calstudy.pipeline.outputs import output_command
from calstudy.pipeline.steps import declared, step_names
from tests.repository import REPO

STEPS_DIR = REPO / "src" / "calstudy" / "pipeline" / "steps"
RULES_DIR = REPO / "workflow" / "rules"

#: Steps whose outputs are temporary parts of another step's, replayed by that step's command: a
#: verification batch's or refinement round's history names the whole verification (``Step.replay``);
#: a sweep's chunks (config/ci.yaml chunks two sweeps) are merged by ``linear``, whose history is the
#: command that computes the whole sweep at once — so its replay checks that the merge changes no number.
NOT_REPLAYED = {"verification_batch": "verify", "verification_refine": "verify", "linear_chunk": "linear"}
#: Steps whose every command is replayed, not one per rule: each sweep's linear stage, chunked or not (cheap).
REPLAY_EVERY = {"linear"}


def _rules() -> dict[str, str]:
    """Rule name -> the step its params name (``**step_params("NAME"...)``; "" for none), for every rule of the workflow."""
    out = {}
    for path in [REPO / "Snakefile", *sorted(RULES_DIR.glob("*.smk"))]:
        for block in re.split(r"^rule ", path.read_text(), flags=re.M)[1:]:
            name = block.split(":", 1)[0].strip()
            match = re.search(r'\*\*step_params\("(\w+)"', block)
            out[name] = match.group(1) if match else ""
    return out


def _parser(step: declaration.Step):
    import argparse

    parser = argparse.ArgumentParser(prog=f"calstudy run {step.name}", exit_on_error=False)
    declaration.add_arguments(step, parser, "config/config.yaml")
    return parser


# -- the declarations ------------------------------------------------------------------------------


@pytest.mark.parametrize("name", step_names())
def test_a_steps_declaration_matches_its_run(name):
    step = declared(name)
    assert step.name == name and step.help and step.module == f"calstudy.pipeline.steps.{name}"
    module = sys.modules[step.module]
    params = inspect.signature(module.run).parameters
    assert all(p.kind is inspect.Parameter.KEYWORD_ONLY or p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    assert "provenance" in params, "every step writes its provenance"
    for slot in step.slots:
        assert slot.name in params, f"{name}: slot {slot.name!r} is not an argument of run"
    takes_more = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in params.values())
    named = {s.name for s in step.slots} | {"provenance"} | ({step.settings_as} if step.settings_as else set())
    if step.settings is None or step.settings_as is not None:
        assert set(params) - {p for p in params if params[p].kind is inspect.Parameter.VAR_KEYWORD} == named
    else:
        # the rest of run's arguments come from the settings (checked against the config in the replay test)
        assert takes_more or set(params) >= named


def test_every_rule_runs_a_declared_step_and_every_step_has_a_rule():
    rules = _rules()
    steps = set(step_names())
    assert {rule for rule, step in rules.items() if not step} == {"reports"}, "only the target runs no step"
    assert {step for step in rules.values() if step} == steps, "a step without a rule, or a rule naming no step"
    for path in RULES_DIR.glob("*.smk"):
        scripts = set(re.findall(r'script:\n\s+"([^"]+)"', path.read_text()))
        assert scripts <= {"../scripts/step.py"}, (path.name, scripts)
    assert sorted(p.name for p in (REPO / "workflow" / "scripts").iterdir() if p.suffix == ".py") == ["step.py"]


def _example_value(slot: declaration.Slot, i: int):
    if slot.type is int:
        value = i + 1
    elif slot.choices:
        value = slot.choices[-1]
    else:
        value = f"dir {i}/{slot.name}.nc"  # a space: the command must quote it
    return [value, value] if slot.many else value


@pytest.mark.parametrize("name", step_names())
def test_a_steps_command_parses_back_to_its_values(name):
    step = declared(name)
    values = {s.name: _example_value(s, i) for i, s in enumerate(step.slots) if s.in_command}
    files = ["config/config.yaml", "my study.yaml"]
    words = shlex.split(declaration.command(step, values, configfiles=files))
    assert words[:3] == ["calstudy", "run", name]
    args = _parser(step).parse_args(words[3:])
    assert {s.name: getattr(args, s.name) for s in step.slots if s.in_command} == values
    assert (args.configfile == files) if step.reads_config else not hasattr(args, "configfile")


@pytest.mark.parametrize("name", step_names())
def test_a_job_maps_onto_the_steps_values(name):
    """A Snakemake job's namespaces (by slot key) give the values the command line gives."""
    step = declared(name)
    spaces: dict[str, dict] = {"wildcard": {}, "param": {}, "input": {}, "output": {}}
    expected = {}
    for i, slot in enumerate(step.slots):
        value = _example_value(slot, i)
        raw = [str(v) for v in value] if slot.many else str(value)
        if slot.source == "inputs":
            spaces["input"] = {"a": "x.nc", "b": ["y.nc", "z.nc"]}
            expected[slot.name] = {"a": "x.nc", "b": ["y.nc", "z.nc"]}
            continue
        key = slot.snakemake_key
        spaces[slot.source]["*" if key == "*" else key] = raw
        expected[slot.name] = value

    class Space(dict):
        def __getitem__(self, key):
            if isinstance(key, int):
                return list(self.values())[key]
            return super().__getitem__(key)

        def __iter__(self):
            return iter(self["*"]) if "*" in self else iter(self.values())

    sm = SimpleNamespace(
        wildcards=Space(spaces["wildcard"]),
        params=Space(spaces["param"]),
        input=Space(spaces["input"]),
        output=Space(spaces["output"]),
    )
    assert declaration.values_from_snakemake(step, sm) == expected


# -- how a step writes -----------------------------------------------------------------------------

#: Calls that write a file; a step makes them only through calstudy.pipeline.outputs (or the recording writer).
WRITES = {"open", "write_text", "write_bytes", "savefig", "to_netcdf", "atomic_write", "atomic_path"}
#: Writers a step may import (each atomic, each with the output's provenance where the format has room).
WRITERS = {"calstudy.pipeline.outputs", "calstudy.presentation.recording", "calstudy.pipeline.verification_jobs"}


def _writes(source: str) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""
            if name in WRITES:
                found.append(f"{name}() at line {node.lineno}")
        elif isinstance(node, ast.ImportFrom) and node.module == "calstudy.data.netcdf":
            found += [f"imports {a.name} from calstudy.data.netcdf" for a in node.names if a.name.startswith("write")]
        elif isinstance(node, ast.ImportFrom) and node.module == "calstudy.data.atomic":
            found.append("imports calstudy.data.atomic")
    return found


@pytest.mark.parametrize(
    "path", [*sorted(STEPS_DIR.glob("*.py")), STEPS_DIR.parent / "verification_jobs.py"], ids=lambda p: p.stem
)
def test_a_step_writes_only_through_the_output_writers(path):
    assert _writes(path.read_text()) == [], f"{path.name} writes outside calstudy.pipeline.outputs"


def test_the_write_check_finds_a_direct_write():
    planted = (
        "from pathlib import Path\nfrom calstudy.data.netcdf import write_dataset\ndef run(md):\n    Path(md).write_text('x')\n"
    )
    assert _writes(planted) == ["imports write_dataset from calstudy.data.netcdf", "write_text() at line 4"]


# -- the history of every output reproduces it -----------------------------------------------------


@functools.cache
def _commands(root: Path) -> dict[str, list[Path]]:
    """Each stand-alone command found in the study's outputs -> the files that name it (read once per worker)."""
    out: dict[str, list[Path]] = {}
    for path in sorted([*(root / "results").rglob("*"), *(root / "reports").rglob("*")]):
        if path.is_file() and path.suffix in (".nc", ".md", ".png", ".svg", ".html"):
            command = output_command(path)
            assert command, f"{path.relative_to(root)} names no command that reproduces it"
            out.setdefault(command, []).append(path)
    return out


def _outputs(command: str) -> list[str]:
    """The output paths (files or folders) of a command, from its step's declaration."""
    words = shlex.split(command)
    step = declared(words[2])
    args = _parser(step).parse_args(words[3:])
    paths: list[str] = []
    for slot in step.slots:
        if slot.source == "output":
            value = getattr(args, slot.name)
            paths += value if slot.many else [value]
    return paths


def _files(path: Path) -> list[Path]:
    """The files of an output (a folder's files, Snakemake's own markers left out)."""
    if not path.is_dir():
        return [path]
    return sorted(p for p in path.rglob("*") if p.is_file() and not p.name.startswith(".snakemake"))


def _same_dataset(a: Path, b: Path) -> None:
    volatile = ("history", "wall_time_s")
    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        assert set(x.variables) == set(y.variables), a.name
        for name in x.variables:
            u, v = x[name], y[name]
            assert u.dims == v.dims and u.attrs == v.attrs, (a.name, name)
            if u.dtype.kind in "fc":
                assert np.array_equal(u.values, v.values, equal_nan=True), (a.name, name)
            else:
                assert np.array_equal(u.values, v.values), (a.name, name)
        drop = lambda attrs: {k: str(val) for k, val in attrs.items() if k not in volatile}  # noqa: E731
        assert drop(x.attrs) == drop(y.attrs), a.name


def _same_file(a: Path, b: Path) -> None:
    if a.suffix == ".nc":
        _same_dataset(a, b)
    elif a.suffix == ".rrd":
        rerun = Path(sys.executable).with_name("rerun")
        proc = subprocess.run([str(rerun), "rrd", "compare", str(a), str(b)], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, (a.name, proc.stdout[-2000:], proc.stderr[-2000:])
    else:
        assert a.read_bytes() == b.read_bytes(), a.name


def _replayed(commands: dict[str, list[Path]], name: str) -> dict[str, list[Path]]:
    """The commands of step ``name`` to replay: the first of each group that differs in a param (the rule:
    a figure's ``kind``), so that one output of every rule is replayed."""
    chosen: dict[tuple, str] = {}
    step = declared(name)
    for command in sorted(c for c in commands if shlex.split(c)[2] == name):
        args = _parser(step).parse_args(shlex.split(command)[3:])
        key = tuple(str(getattr(args, s.name)) for s in step.slots if s.source == "param" and s.in_command)
        chosen.setdefault((command,) if name in REPLAY_EVERY else key, command)
    return {c: commands[c] for c in chosen.values()}


@pytest.mark.slow
def test_every_output_names_a_command_that_writes_it(ci_results):
    """Every dataset, summary, figure and page of the ci study names a ``calstudy run`` command whose outputs hold it."""
    for command, named_by in _commands(ci_results).items():
        outputs = {str(f.relative_to(ci_results)) for o in _outputs(command) for f in _files(ci_results / o)}
        assert {str(p.relative_to(ci_results)) for p in named_by} <= outputs, command


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(set(step_names()) - set(NOT_REPLAYED)))
def test_the_history_of_a_steps_outputs_reproduces_them(name, ci_results, tmp_path, monkeypatch):
    """One command of step ``name`` per rule, named by outputs of the ci study, run on its own in a copy: the same files."""
    from calstudy.cli import main

    commands = _replayed(_commands(ci_results), name)
    assert commands, f"no output of the ci study names a `calstudy run {name}` command"
    scratch = tmp_path / "study"
    scratch.mkdir()
    for folder in ci_results.iterdir():  # hard links: cheap; every output is removed below before it is written
        subprocess.run(["cp", "-al", str(folder), str(scratch / folder.name)], check=True)
    monkeypatch.chdir(scratch)
    monkeypatch.setenv("CALSTUDY_WORKER", "0")
    for command in commands:
        outputs = _outputs(command)
        for out in outputs:  # as Snakemake does before a job: and a hard link is never written through
            target = scratch / out
            shutil.rmtree(target) if target.is_dir() else target.unlink(missing_ok=True)
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(shlex.split(command)[1:]) == 0, command
        for out in outputs:
            old, new = _files(ci_results / out), _files(scratch / out)
            assert [p.relative_to(ci_results) for p in old] == [p.relative_to(scratch) for p in new], out
            for a, b in zip(old, new, strict=True):
                _same_file(a, b)


@pytest.mark.slow
def test_every_rules_outputs_are_replayed(ci_results):
    """The replayed steps cover every rule whose outputs stay; the others' parts are replayed by the step they name."""
    replayed = {shlex.split(c)[2] for c in _commands(ci_results)}
    assert replayed == set(step_names()) - set(NOT_REPLAYED)
    for part, whole in NOT_REPLAYED.items():
        assert whole in replayed, part
        replay = declared(part).replay
        if replay is not None:  # its outputs' history is the whole's command
            assert replay({"model": "m"})[0] is declared(whole)
