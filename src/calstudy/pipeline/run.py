"""``calstudy run STEP ...``: one workflow step on its own, through the same function Snakemake calls.

Steps that read the configuration take ``--configfile`` (repeatable, merged in order; default
``config/config.yaml`` of the working directory) and cut their settings from it with
:mod:`calstudy.pipeline.settings`, exactly as the workflow does. Each output's ``history``
attribute holds the ``calstudy run`` command that reproduces it, e.g.::

    calstudy run grid --configfile config/config.yaml --sweep damping --output results/grid/damping.nc
    calstudy run figure --configfile config/config.yaml --kind figure6 --linear results/linear/damping.nc \\
        --png reports/figure6.png --vector reports/figure6.svg
"""

from __future__ import annotations

import argparse
import importlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from calstudy.pipeline import settings as _settings
from calstudy.pipeline.provenance import Provenance, logged
from calstudy.pipeline.steps import STEPS


class _Canonical:
    """:mod:`calstudy.pipeline.settings` as the workflow passes it: through its canonical JSON.

    The rules hand a step ``settings.as_json(...)`` (sorted keys); a step that iterates a mapping
    (e.g. the Sobol' dimensions of ``valid_search``) must see the same order here, or the
    stand-alone command in an output's ``history`` would not reproduce that output.
    """

    def __getattr__(self, name: str) -> Callable[..., Any]:
        build = getattr(_settings, name)

        def canonical(*args: Any, **kwargs: Any) -> Any:
            return json.loads(_settings.as_json(build(*args, **kwargs)))

        return canonical


step_settings = _Canonical()

__all__ = ["add_run_parser", "run_step"]

DEFAULT_CONFIG = Path("config") / "config.yaml"


def _config(args: argparse.Namespace) -> tuple[dict[str, Any], list[str]]:
    from calstudy.pipeline.config import load_config

    files = args.configfile or [str(DEFAULT_CONFIG)]
    return load_config(files), files


def _prov(args: argparse.Namespace, words: list[Any], config: dict | None, files: list[str]) -> Provenance:
    return Provenance.for_step(args.step, words, config=config, configfiles=files)


def _grid(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.grid")
    prov = _prov(a, ["--sweep", a.sweep, "--output", a.output], config, files)
    step.run(sweep=a.sweep, settings=step_settings.grid(config, a.sweep), output=a.output, provenance=prov)


def _linear_chunk(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.linear_chunk")
    words = ["--grid", a.grid, "--index", a.index, "--count", a.count, "--output", a.output]
    step.run(
        grid=a.grid, index=a.index, count=a.count, output=a.output, provenance=Provenance("", _prov(a, words, None, []).command)
    )


def _linear(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.linear")
    chunks = a.chunk or []
    words = [
        "--grid",
        a.grid,
        *(["--compute"] if a.compute else [w for c in chunks for w in ("--chunk", c)]),
        "--output",
        a.output,
    ]
    prov = Provenance("", _prov(a, words, None, []).command)
    step.run(grid=a.grid, chunks=chunks, output=a.output, compute=a.compute, provenance=prov)


def _nominal(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.nominal")
    overrides = step_settings.nominal(config, [a.model])["overrides"][a.model]
    prov = _prov(a, ["--model", a.model, "--output", a.output], config, files)
    step.run(model=a.model, overrides=overrides, output=a.output, provenance=prov)


def _figure(a: argparse.Namespace) -> None:
    config, _ = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.figure")
    step.run(kind=a.kind, linear=a.linear, png=a.png, vector=a.vector, **step_settings.figure(config))


def _verify(a: argparse.Namespace) -> None:
    from calstudy.pipeline.config import plan

    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.verify")
    s = step_settings.verify(config, plan(config).verification_cases[a.model])
    prov = _prov(a, ["--model", a.model, "--output", a.output, "--trajectories", a.trajectories], config, files)
    step.run(model=a.model, **s, output=a.output, trajectories=a.trajectories, provenance=prov)


def _verification_table(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.verification_table")
    prov = _prov(a, [*a.tables, "--csv", a.csv, "--nc", a.nc], config, files)
    step.run(tables=a.tables, csv_path=a.csv, nc=a.nc, provenance=prov)


def _verification_figure(a: argparse.Namespace) -> None:
    importlib.import_module("calstudy.pipeline.steps.verification_figure").run(tables=a.tables, png=a.png)


def _verification_summary(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.verification_summary")
    step.run(tables=a.tables, md=a.md, provenance=_prov(a, [*a.tables, "--md", a.md], None, []))


def _beyond(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.beyond")
    prov = _prov(a, ["--case", a.case, "--output", a.output, "--trajectories", a.trajectories], config, files)
    step.run(name=a.case, **step_settings.beyond(config, a.case), output=a.output, trajectories=a.trajectories, provenance=prov)


def _beyond_figure(a: argparse.Namespace) -> None:
    importlib.import_module("calstudy.pipeline.steps.beyond_figure").run(dataset=a.dataset, png=a.png)


def _beyond_summary(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.beyond_summary")
    prov = _prov(a, ["--case", a.case, "--dataset", a.dataset, "--md", a.md], None, files)
    step.run(name=a.case, **step_settings.beyond_summary(config, a.case), dataset=a.dataset, md=a.md, provenance=prov)


def _scan(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.scan")
    prov = _prov(a, ["--model", a.model, "--output", a.output], config, files)
    step.run(model=a.model, **step_settings.scan(config), output=a.output, provenance=prov)


def _mechanism(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.mechanism")
    words = ["--model", a.model, "--contributions", a.contributions, "--sensitivities", a.sensitivities]
    prov = _prov(a, words, config, files)
    step.run(
        model=a.model,
        **step_settings.mechanism(config, a.model),
        contributions=a.contributions,
        sensitivities=a.sensitivities,
        provenance=prov,
    )


def _scan_figure(a: argparse.Namespace) -> None:
    importlib.import_module("calstudy.pipeline.steps.scan_figure").run(scans=a.scans, png=a.png)


def _nonlinear_summaries(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.nonlinear_summaries")
    step.run(
        scans=a.scans,
        contributions=a.contributions,
        sensitivities=a.sensitivities,
        scan_md=a.scan_md,
        mechanism_md=a.mechanism_md,
    )


def _coincidence(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.coincidence")
    prov = _prov(a, ["--model", a.model, "--output", a.output], config, files)
    step.run(model=a.model, **step_settings.coincidence(config, a.model), output=a.output, provenance=prov)


def _coincidence_figure(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.coincidence_figure")
    step.run(datasets=a.datasets, condition_png=a.condition_png, secular_png=a.secular_png)


def _coincidence_summary(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.coincidence_summary")
    step.run(datasets=a.datasets, md=a.md, provenance=_prov(a, [*a.datasets, "--md", a.md], None, []))


def _valid_search(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.valid_search")
    prov = _prov(a, ["--model", a.model, "--output", a.output], config, files)
    step.run(model=a.model, **step_settings.valid_search(config, a.model), output=a.output, provenance=prov)


def _tuning(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.tuning")
    prov = _prov(a, ["--sweep", a.sweep, "--output", a.output], config, files)
    step.run(sweep=a.sweep, **step_settings.tuning(config, a.sweep), output=a.output, provenance=prov)


def _validity_summary(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.validity_summary")
    step.run(searches=a.searches, tunings=a.tunings or [], md=a.md, png=a.png)


def _damping(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.damping")
    prov = _prov(a, ["--case", a.case, "--output", a.output], config, files)
    step.run(case=a.case, **step_settings.damping(config, a.case), output=a.output, provenance=prov)


def _damping_figure(a: argparse.Namespace) -> None:
    importlib.import_module("calstudy.pipeline.steps.damping_figure").run(datasets=a.datasets, png=a.png)


def _damping_summary(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.damping_summary")
    step.run(datasets=a.datasets, md=a.md, provenance=_prov(a, [*a.datasets, "--md", a.md], None, []))


def _hypotheses(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.hypotheses")
    prov = _prov(a, ["--combination", a.combination, "--output", a.output], config, files)
    step.run(**step_settings.hypotheses(config, a.combination), output=a.output, provenance=prov)


def _hypotheses_merge(a: argparse.Namespace) -> None:
    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.hypotheses_merge")
    prov = _prov(a, [*a.datasets, "--nc", a.nc, "--csv", a.csv], config, files)
    step.run(datasets=a.datasets, **step_settings.hypotheses_merge(config), nc=a.nc, csv_path=a.csv, provenance=prov)


def _hypotheses_figure(a: argparse.Namespace) -> None:
    config, _ = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.hypotheses_figure")
    step.run(dataset=a.dataset, png=a.png, vector=a.vector, **step_settings.figure(config))


def _hypotheses_summary(a: argparse.Namespace) -> None:
    step = importlib.import_module("calstudy.pipeline.steps.hypotheses_summary")
    step.run(dataset=a.dataset, md=a.md, provenance=_prov(a, ["--dataset", a.dataset, "--md", a.md], None, []))


def _report(a: argparse.Namespace) -> None:
    from calstudy.physics.models import MODELS

    config, files = _config(a)
    step = importlib.import_module("calstudy.pipeline.steps.report")
    s = step_settings.report(config)
    f = s["figures"]
    captions = [str(Path(a.captions) / f"{n}.rst") for n in ("paper_figure", "stability_map", "sweep")]
    step.run(
        settings=s,
        nominal=[f"results/nominal/{m}.nc" for m in MODELS],
        linear=[f"results/linear/{n}.nc" for n in config["sweeps"]],
        grids=[f"results/grid/{n}.nc" for n in config["sweeps"]],
        paper_figures=[f"reports/figure{i}.png" for i in (6, 7, 8)],
        maps=[f"reports/stability_map_{n}.png" for n in f["stability_maps"]],
        root_loci=[f"reports/sweep_{n}.png" for n in f["root_loci"]],
        errata=a.errata,
        captions=captions,
        extras=dict(e.split("=", 1) for e in a.extra),
        output=a.output,
        config=config,
        cli_configfiles=[p for p in files if Path(p).resolve() != DEFAULT_CONFIG.resolve()],
    )


def _add(
    sub: Any, name: str, func: Callable[[argparse.Namespace], None], help: str, *, config: bool = True
) -> argparse.ArgumentParser:
    p = sub.add_parser(name, help=help, description=help)
    if config:
        p.add_argument("--configfile", action="append", help=f"config files, merged in order (default {DEFAULT_CONFIG})")
    p.set_defaults(run_step=func)
    return p


def add_run_parser(sub: Any) -> None:
    """Add ``run STEP ...`` to the ``calstudy`` sub-command parsers ``sub``."""
    run = sub.add_parser("run", help="run one workflow step on its own (the function Snakemake calls)")
    steps = run.add_subparsers(dest="step", required=True, metavar="STEP")
    p = _add(steps, "grid", _grid, "the parameter grid of one sweep")
    p.add_argument("--sweep", required=True, help="name of the sweep (config sweeps:)")
    p.add_argument("--output", required=True)
    p = _add(steps, "linear_chunk", _linear_chunk, "eigenanalysis of one chunk of a grid", config=False)
    p.add_argument("--grid", required=True)
    p.add_argument("--index", type=int, required=True, help="chunk index, 0 <= index < count")
    p.add_argument("--count", type=int, required=True, help="number of chunks")
    p.add_argument("--output", required=True)
    p = _add(steps, "linear", _linear, "merge the chunks of a sweep (or compute it whole)", config=False)
    p.add_argument("--grid", required=True)
    group = p.add_mutually_exclusive_group(required=True)
    group.add_argument("--chunk", action="append", help="chunk dataset (repeat for every chunk)")
    group.add_argument("--compute", action="store_true", help="compute the eigenanalysis of the whole grid here")
    p.add_argument("--output", required=True)
    p = _add(steps, "nominal", _nominal, "the eigenvalues of one model at its base parameters")
    p.add_argument("--model", required=True)
    p.add_argument("--output", required=True)
    p = _add(steps, "figure", _figure, "one figure of the linear stage (PNG and SVG)")
    p.add_argument("--kind", required=True, choices=["figure6", "figure7", "figure8", "stability_map", "sweep"])
    p.add_argument("--linear", required=True)
    p.add_argument("--png", required=True)
    p.add_argument("--vector", required=True)
    p = _add(steps, "verify", _verify, "nonlinear verification of one model")
    p.add_argument("--model", required=True)
    p.add_argument("--output", required=True)
    p.add_argument("--trajectories", required=True)
    p = _add(steps, "verification_table", _verification_table, "the verification tables joined (CSV, NetCDF)")
    p.add_argument("tables", nargs="+")
    p.add_argument("--csv", required=True)
    p.add_argument("--nc", required=True)
    p = _add(steps, "verification_figure", _verification_figure, "the verification figure", config=False)
    p.add_argument("tables", nargs="+", help="the per-model tables results/verification/<model>.nc")
    p.add_argument("--png", required=True)
    p = _add(steps, "verification_summary", _verification_summary, "the verification text", config=False)
    p.add_argument("tables", nargs="+", help="the per-model tables results/verification/<model>.nc")
    p.add_argument("--md", required=True)
    p = _add(steps, "beyond", _beyond, "runs at growing amplitude for one case")
    p.add_argument("--case", required=True, help="a key of beyond.cases")
    p.add_argument("--output", required=True)
    p.add_argument("--trajectories", required=True)
    p = _add(steps, "beyond_figure", _beyond_figure, "the figure of one amplitude-study case", config=False)
    p.add_argument("--dataset", required=True)
    p.add_argument("--png", required=True)
    p = _add(steps, "beyond_summary", _beyond_summary, "the text of one amplitude-study case")
    p.add_argument("--case", required=True)
    p.add_argument("--dataset", required=True)
    p.add_argument("--md", required=True)
    p = _add(steps, "scan", _scan, "a random stability scan of one model")
    p.add_argument("--model", required=True)
    p.add_argument("--output", required=True)
    p = _add(steps, "mechanism", _mechanism, "coupling contributions and elasticities of one model")
    p.add_argument("--model", required=True)
    p.add_argument("--contributions", required=True)
    p.add_argument("--sensitivities", required=True)
    p = _add(steps, "scan_figure", _scan_figure, "the figure of the random scans", config=False)
    p.add_argument("--scans", nargs="+", required=True)
    p.add_argument("--png", required=True)
    p = _add(steps, "nonlinear_summaries", _nonlinear_summaries, "the texts of the scans and the mechanism", config=False)
    p.add_argument("--scans", nargs="+", required=True)
    p.add_argument("--contributions", nargs="+", required=True)
    p.add_argument("--sensitivities", nargs="+", required=True)
    p.add_argument("--scan-md", required=True)
    p.add_argument("--mechanism-md", required=True)
    p = _add(steps, "coincidence", _coincidence, "coincident frequencies, Jordan block, secular growth of one model")
    p.add_argument("--model", required=True, help="a key of coincidence.models")
    p.add_argument("--output", required=True)
    p = _add(steps, "coincidence_figure", _coincidence_figure, "the figures of the coincidence study", config=False)
    p.add_argument("--datasets", nargs="+", required=True)
    p.add_argument("--condition-png", required=True)
    p.add_argument("--secular-png", required=True)
    p = _add(steps, "coincidence_summary", _coincidence_summary, "the text of the coincidence study", config=False)
    p.add_argument("datasets", nargs="+")
    p.add_argument("--md", required=True)
    p = _add(steps, "valid_search", _valid_search, "search a model's box for an instability inside its valid domain")
    p.add_argument("--model", required=True)
    p.add_argument("--output", required=True)
    p = _add(steps, "tuning", _tuning, "critical values of one tuned sweep at its tuned point and detuned")
    p.add_argument("--sweep", required=True, help="a one-axis sweep with a tune: entry")
    p.add_argument("--output", required=True)
    p = _add(steps, "validity_summary", _validity_summary, "the validity section and figure", config=False)
    p.add_argument("--searches", nargs="+", required=True)
    p.add_argument("--tunings", nargs="*")
    p.add_argument("--md", required=True)
    p.add_argument("--png", required=True)
    p = _add(steps, "damping", _damping, "one damping-paradox case: maps of max σ over the dampings and the detuning")
    p.add_argument("--case", required=True, help="a key of damping.cases")
    p.add_argument("--output", required=True)
    p = _add(steps, "damping_figure", _damping_figure, "the figure of the damping-paradox study", config=False)
    p.add_argument("--datasets", nargs="+", required=True)
    p.add_argument("--png", required=True)
    p = _add(steps, "damping_summary", _damping_summary, "the text of the damping-paradox study", config=False)
    p.add_argument("datasets", nargs="+")
    p.add_argument("--md", required=True)
    p = _add(steps, "hypotheses", _hypotheses, "one combination of variants through the paper's three signatures")
    p.add_argument("--combination", required=True, help="faithful, a variant, or variants joined by + (registry order)")
    p.add_argument("--output", required=True)
    p = _add(steps, "hypotheses_merge", _hypotheses_merge, "the hypothesis table (NetCDF and CSV), ranked")
    p.add_argument("datasets", nargs="+", help="the per-combination datasets results/hypotheses/<combination>.nc")
    p.add_argument("--nc", required=True)
    p.add_argument("--csv", required=True)
    p = _add(
        steps, "hypotheses_figure", _hypotheses_figure, "Figures 6-8 of the best or closest hypothesis beside the faithful model"
    )
    p.add_argument("--dataset", required=True)
    p.add_argument("--png", required=True)
    p.add_argument("--vector", required=True)
    p = _add(steps, "hypotheses_summary", _hypotheses_summary, "the text of the hypothesis table", config=False)
    p.add_argument("--dataset", required=True)
    p.add_argument("--md", required=True)
    p = _add(steps, "report", _report, "reports/index.html from the stored results (run in the study's directory)")
    p.add_argument("--extra", action="append", default=[], metavar="NAME=PATH", help="an extra section from a file")
    p.add_argument("--errata", default="docs/errata.md")
    p.add_argument("--captions", default="workflow/report", help="folder of the reST captions")
    p.add_argument("--output", default="reports/index.html")
    missing = set(STEPS) - set(steps.choices)
    assert not missing, missing  # every step has its command


def run_step(args: argparse.Namespace) -> int:
    """Run the step chosen on the command line (``args`` from :func:`add_run_parser`); return 0."""
    with logged(None):
        args.run_step(args)
    return 0
