"""A workflow step declared once: its slots, its settings, the command that reproduces its outputs.

Every module of :mod:`calstudy.pipeline.steps` holds one step: an entry function ``run`` (keyword
arguments only) and a :class:`Step` beside it that names each argument's *slot* — where the value
comes from under Snakemake (a wildcard, a param, an input or an output of the rule) and how it is
spelled on the command line. From that one declaration come

- the job's call (:func:`run_job`, what ``workflow/scripts/step.py`` does for every rule),
- the stand-alone command ``calstudy run STEP`` and its ``--help`` (:func:`add_arguments`,
  :func:`values_from_args`),
- the command written into every output's ``history`` (:func:`command`), the same words whichever
  route ran the step, so an output's history cannot drift from what produced it,
- the rule's params (:func:`rule_params`: the step's name, the digest of the sources it runs and
  its settings from the configuration).

A step's settings (``Step.settings``) name a function of :mod:`calstudy.pipeline.settings` of the
configuration and of the step's wildcard values (:func:`settings_json`); both routes pass them
through the same canonical JSON, so a mapping's order is the same in a Snakemake job and in a
stand-alone run.

Step modules import their heavy dependencies inside ``run``: the workflow reads every
declaration while it builds the DAG, and ``calstudy run --help`` lists them all.

>>> step = Step("example", "an example", (wildcard("sweep", "the sweep"), output("output", "the dataset")), settings="grid")
>>> command(step, {"sweep": "damping", "output": "results/x.nc"}, configfiles=["config/config.yaml"])
'calstudy run example --configfile config/config.yaml --sweep damping --output results/x.nc'
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import json
import os
import shlex
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any, Literal

from calstudy.pipeline.provenance import CONFIGFILES_ENV, Provenance, display

__all__ = [
    "Slot",
    "Step",
    "add_arguments",
    "call",
    "command",
    "input_",
    "output",
    "param",
    "run_job",
    "values_from_args",
    "values_from_snakemake",
    "wildcard",
]

Source = Literal["wildcard", "param", "input", "output", "inputs"]



@dataclass(frozen=True)
class Slot:
    """One keyword argument of a step's ``run``.

    Attributes
    ----------
    name
        The keyword of ``run``; the command line spells it ``--name`` (``_`` as ``-``).
    source
        Under Snakemake: ``wildcard``, ``param``, ``input`` or ``output`` of the rule (named
        ``key``), or ``inputs`` — all of the rule's named inputs as one mapping.
    help
        The ``--help`` text.
    key
        The name in Snakemake's namespace when it differs from ``name``; an int picks an unnamed
        entry, ``"*"`` takes the whole namespace as a list.
    many
        A list of values (``--name A B C``).
    type
        Converts a value (a wildcard or a command-line word) to what ``run`` takes.
    choices
        The allowed values, if restricted.
    in_command
        False for a value that the stand-alone command works out itself: the part files a merge
        job reads (the stand-alone command computes the whole in one go) or inputs derived from
        the configuration (``derive``).
    derive
        For a slot not in the command: its stand-alone value, from the study and the values of
        the slots in the command.
    """

    name: str
    source: Source
    help: str = ""
    key: str | int | None = None
    many: bool = False
    type: Callable[[Any], Any] = str
    choices: tuple[str, ...] | None = None
    in_command: bool = True
    derive: Callable[..., Any] | None = None

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")

    @property
    def snakemake_key(self) -> str | int:
        return self.name if self.key is None else self.key


def wildcard(name: str, help: str, *, key: str | None = None, type: Callable[[Any], Any] = str, **kw: Any) -> Slot:
    """A value taken from the rule's wildcard ``key`` (default ``name``)."""
    return Slot(name, "wildcard", help, key=key, type=type, **kw)


def param(name: str, help: str, *, key: str | None = None, **kw: Any) -> Slot:
    """A value taken from the rule's params (a param the rule sets besides :func:`rule_params`)."""
    return Slot(name, "param", help, key=key, **kw)


def input_(name: str, help: str, *, key: str | int | None = None, **kw: Any) -> Slot:
    """An input file (or files, ``many=True``) of the step."""
    return Slot(name, "input", help, key=key, **kw)


def output(name: str, help: str, *, key: str | int | None = None, **kw: Any) -> Slot:
    """An output file or folder of the step."""
    return Slot(name, "output", help, key=key, **kw)


@dataclass(frozen=True)
class Step:
    """A workflow step: what ``calstudy run NAME`` and every rule that runs it know of it.

    Attributes
    ----------
    name
        The step's name: its module under :mod:`calstudy.pipeline.steps` and ``calstudy run NAME``.
    help
        One line: what the step makes.
    slots
        The arguments of ``run`` that come from the job or the command line, in command order.
    settings
        The name of the :mod:`calstudy.pipeline.settings` function that cuts what the step needs
        from the configuration (:func:`settings_json`), or None for a step that reads none.
    settings_as
        None: the settings' keys are keyword arguments of ``run``; else the one keyword that takes them.
    uses_config
        The step's command takes ``--configfile`` (implied by ``settings``).
    replay
        For a step whose outputs are parts of another step's (a batch of a merge): ``(step, values)``
        of the command that reproduces them, written into their history instead of the step's own.
    """

    name: str
    help: str
    slots: tuple[Slot, ...]
    settings: str | None = None
    settings_as: str | None = None
    uses_config: bool = False
    replay: Callable[[Mapping[str, Any]], tuple[Step, Mapping[str, Any]]] | None = None

    @property
    def module(self) -> str:
        """The step's module (a step's name is its module's)."""
        return f"calstudy.pipeline.steps.{self.name}"

    @property
    def reads_config(self) -> bool:
        return self.uses_config or self.settings is not None

    def slot(self, name: str) -> Slot:
        return next(s for s in self.slots if s.name == name)

    def wildcard_values(self, values: Mapping[str, Any]) -> dict[str, Any]:
        """The values of the wildcard slots (what the settings function takes)."""
        return {s.name: values[s.name] for s in self.slots if s.source == "wildcard"}


# -- the values of a step's slots --------------------------------------------------------------------


def _convert(slot: Slot, value: Any) -> Any:
    if slot.many:
        return [slot.type(v) for v in ([value] if isinstance(value, str) else list(value))]
    return slot.type(value)


def _namespace(sm: Any, source: Source) -> Any:
    return {"wildcard": sm.wildcards, "param": sm.params, "input": sm.input, "output": sm.output}[source]


def values_from_snakemake(step: Step, sm: Any) -> dict[str, Any]:
    """The slot values of a Snakemake job (``sm``: the script's ``snakemake`` object)."""
    values: dict[str, Any] = {}
    for slot in step.slots:
        if slot.source == "inputs":
            values[slot.name] = {k: (v if isinstance(v, str) else list(v)) for k, v in sm.input.items()}
            continue
        space = _namespace(sm, slot.source)
        key = slot.snakemake_key
        raw = list(space) if key == "*" else space[key]
        values[slot.name] = _convert(slot, raw)
    return values


def settings_of(step: Step, study: Any, values: Mapping[str, Any]) -> dict[str, Any] | None:
    """The step's settings through their canonical JSON (sorted keys), as a rule's params carry them."""
    if step.settings is None:
        return None
    return json.loads(settings_json(step, study, step.wildcard_values(values)))


def as_json(settings: Mapping[str, Any]) -> str:
    """Settings as canonical JSON (sorted keys): equal content, equal string."""
    return json.dumps(settings, sort_keys=True)


def settings_function(step: Step) -> Callable[..., Mapping[str, Any]]:
    """The :mod:`calstudy.pipeline.settings` function the step names.

    Looked up by name, not imported: the settings are computed where the rule's params are (in
    Snakemake's process, or by ``calstudy run``) and the job runs on their values, so the settings
    module is no source of the step (:func:`calstudy.pipeline.sources.step_digest`).
    """
    assert step.settings is not None, f"step {step.name} reads no settings"
    return getattr(importlib.import_module("calstudy.pipeline.settings"), step.settings)


def settings_json(step: Step, study: Any, wildcards: Mapping[str, Any]) -> str:
    """The step's settings as canonical JSON (sorted keys): its settings function of the configuration,
    of the wildcards it names (by their slot names) and, if it asks for ``plan``, of the study's plan."""
    function = settings_function(step)
    names = inspect.signature(function).parameters
    kwargs = {k: v for k, v in wildcards.items() if k in names}
    if "plan" in names:
        kwargs["plan"] = study.plan
    return as_json(function(study.config, **kwargs))


def command(step: Step, values: Mapping[str, Any], *, configfiles: Sequence[str] = ()) -> str:
    """``calstudy run STEP [--configfile F]... --slot VALUE ...``: the stand-alone command of ``values``."""
    words = ["calstudy", "run", step.name]
    if step.reads_config:
        for f in configfiles:
            words += ["--configfile", display(f)]
    for slot in step.slots:
        if not slot.in_command:
            continue
        value = values[slot.name]
        words += [slot.flag, *(str(v) for v in value)] if slot.many else [slot.flag, str(value)]
    return shlex.join(words)


def replay_command(step: Step, values: Mapping[str, Any], configfiles: Sequence[str]) -> str:
    """The command written into the outputs' history: the step's own, or its ``replay`` step's."""
    if step.replay is None:
        return command(step, values, configfiles=configfiles)
    whole, replay_values = step.replay(values)
    return command(whole, replay_values, configfiles=configfiles)


# -- the two routes ------------------------------------------------------------------------------


def call(
    step: Step, values: Mapping[str, Any], study: Any, settings: Mapping[str, Any] | None, *, rule: str | None = None
) -> None:
    """Run the step's entry with ``values``, its ``settings`` (:func:`settings_of`) and its provenance.

    ``study`` (:class:`calstudy.pipeline.study.Study`) gives the configuration and its files for
    a step that reads them; None for one that does not.
    """
    from calstudy.data.netcdf import config_sha256

    config = study.config if study is not None and step.reads_config else None
    files = study.configfiles if study is not None else []
    provenance = Provenance(
        config_sha256(config) if config is not None else "",
        replay_command(step, values, files if step.reads_config else []),
        rule,
        config=config,
        configfiles=tuple(files) if step.reads_config else (),
    )
    kwargs = dict(values)
    if step.settings is not None:
        assert settings is not None, f"step {step.name} takes settings"
        if step.settings_as is None:
            kwargs.update(settings)
        else:
            kwargs[step.settings_as] = dict(settings)
    module = importlib.import_module(step.module)
    module.run(**kwargs, provenance=provenance)


def run_job(step: Step, sm: Any) -> None:
    """Run the Snakemake job ``sm`` through ``step``'s declaration (the step its rule names, ``params.step``)."""
    from calstudy.pipeline.provenance import logged

    files = json.loads(os.environ.get(CONFIGFILES_ENV, "[]"))
    with logged(sm.log[0]):
        values = values_from_snakemake(step, sm)
        settings = json.loads(sm.params.settings) if step.settings is not None else None  # what the rule's params hold
        call(step, values, SimpleNamespace(config=sm.config, configfiles=files), settings, rule=sm.rule)


def add_arguments(step: Step, parser: argparse.ArgumentParser, default_config: str) -> None:
    """The step's command-line arguments: ``--configfile`` if it reads the configuration, one per slot."""
    if step.reads_config:
        parser.add_argument(
            "--configfile", action="append", metavar="FILE", help=f"config files, merged in order (default {default_config})"
        )
    for slot in step.slots:
        if not slot.in_command:
            continue
        kw: dict[str, Any] = {"dest": slot.name, "required": True, "help": slot.help, "type": slot.type}
        if slot.many:
            kw["nargs"] = "*"
        if slot.choices:
            kw["choices"] = slot.choices
        parser.add_argument(slot.flag, **kw)


def values_from_args(step: Step, args: argparse.Namespace, study: Any) -> dict[str, Any]:
    """The slot values of a stand-alone run: the command line's, and the derived ones (from the study)."""
    values = {s.name: getattr(args, s.name) for s in step.slots if s.in_command}
    for slot in step.slots:
        if slot.in_command:
            continue
        if slot.derive is None:
            values[slot.name] = [] if slot.many else None
        else:
            values[slot.name] = slot.derive(study, **values)
    return values


def rule_params(step: Step, study: Any, digest: str) -> dict[str, Any]:
    """A rule's params: the step's name, the digest of its sources and (if it reads any) its settings.

    The settings are a function of the job's wildcards, evaluated by Snakemake per job; a change of
    the configuration reruns exactly the jobs whose settings change.
    """
    # the module, not the bare name: a param that is a prefix of an output path ("report" of
    # "reports/index.html") is a lint finding
    params: dict[str, Any] = {"step": step.module, "code": digest}
    if step.settings is not None:
        slots = [s for s in step.slots if s.source == "wildcard"]

        def settings(wildcards: Any) -> str:
            return settings_json(step, study, {s.name: _convert(s, wildcards[s.snakemake_key]) for s in slots})

        params["settings"] = settings
    return params
