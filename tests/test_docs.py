"""The documents: a figure a doc quotes is what the current code prints; every link and named file resolves.

``docs/`` says how things work and why; a measured table lives in ``reports/`` (rendered by the
pipeline) or carries the revision and the command it came from. Where a doc keeps a figure that a
fast command prints, an HTML comment beside the quote (invisible when rendered) ties the two::

    <!-- check: calstudy eig two-roller --set slip1=0.01 --format json
         eigenvalues[2].growth_rate = 0.0141
         validity.valid = false
         validity.checks[name=web_force_balance].holds = false -->

The first line is a ``calstudy`` command that prints JSON (run in this process by
:func:`calstudy.cli.main`); each further line is ``PATH OP VALUE [± TOLERANCE]``:

* ``PATH``: keys and list indices, ``a.b[0].c``; ``["roller 1"]`` a key with blanks;
  ``[name=contact]`` the entry of a list of objects whose ``name`` is ``contact``;
* ``OP``: ``=``, ``<``, ``>``, or ``contains`` (a string holds ``VALUE``);
* ``VALUE``: a number, ``true``, ``false``, ``null`` or a ``"string"``;
* ``TOLERANCE``: absolute (``± 1e-6``) or relative (``± 0.1%``). Without one a number must round to
  ``VALUE`` as written: half a unit in its last digit (``30.5796`` → ± 5e-5).

A number compared with ``=`` must also appear, as written, in the doc's text before the comment and
after the last heading above it (other checks left out; a Unicode minus counts as ``-``): the check
is tied to the quote a reader sees, not to a copy of it. The checker is tested on planted quotes
below.
"""

from __future__ import annotations

import contextlib
import fnmatch
import io
import json
import re
import shlex
from dataclasses import dataclass
from decimal import Decimal
from functools import cache
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[1]
DOCS = sorted((REPO / "docs").glob("*.md"))
README = REPO / "README.md"

_CHECK = re.compile(r"<!--\s*check:(.*?)-->", re.S)
_HEADING = re.compile(r"^#{1,6} ", re.M)
_FENCE = re.compile(r"^```.*?^```", re.S | re.M)
_LINE = re.compile(
    r"""^(?P<path>(?:[^\s\[]|\[[^\]]*\])+)\s+(?P<op>=|<|>|contains)\s+(?P<value>"[^"]*"|\S+)"""
    r"""(?:\s+±\s*(?P<tol>[0-9.eE+-]+)(?P<percent>%)?)?$"""
)
_PATH_TOKEN = re.compile(r"""\.?([A-Za-z_][A-Za-z0-9_]*)|\[(-?\d+)\]|\["([^"]*)"\]|\[([A-Za-z_]\w*)=([^\]]+)\]""")


@dataclass(frozen=True)
class Assertion:
    """One line of a check: ``path op value`` with the tolerance of ``=`` on a number."""

    path: str
    op: str
    value: Any
    written: str
    tolerance: float | None


@dataclass(frozen=True)
class Check:
    """A check comment of a doc: the command, its assertions, and the doc text it vouches for."""

    doc: str
    line: int
    command: str
    assertions: tuple[Assertion, ...]
    context: str

    @property
    def id(self) -> str:
        return f"{self.doc}:{self.line}"


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def parse_assertion(line: str) -> Assertion:
    """``PATH OP VALUE [± TOL]`` as an :class:`Assertion`; a line that does not parse raises ValueError."""
    m = _LINE.match(line.strip())
    if not m:
        raise ValueError(f"not 'PATH OP VALUE [± TOLERANCE]': {line.strip()!r}")
    written, op = m["value"], m["op"]
    if written.startswith('"'):
        value: Any = written[1:-1]
    elif written in ("true", "false", "null"):
        value = {"true": True, "false": False, "null": None}[written]
    elif (value := _number(written)) is None:
        raise ValueError(f"value {written!r} is not a number, true/false/null or a quoted string: {line.strip()!r}")
    if op in "<>" and not isinstance(value, float):
        raise ValueError(f"{op} needs a number: {line.strip()!r}")
    if op == "contains" and not isinstance(value, str):
        raise ValueError(f"contains needs a quoted string: {line.strip()!r}")
    tolerance = None
    if isinstance(value, float) and op == "=":
        if m["tol"] is None:  # half a unit in the last written digit
            tolerance = 0.5 * 10.0 ** Decimal(written).as_tuple().exponent
        else:
            tolerance = float(m["tol"]) * (abs(value) / 100 if m["percent"] else 1.0)
    elif m["tol"] is not None:
        raise ValueError(f"a tolerance needs '=' and a number: {line.strip()!r}")
    return Assertion(m["path"], op, value, written, tolerance)


def parse_checks(text: str, doc: str) -> list[Check]:
    """Every check comment of a doc's ``text`` (``doc`` names it in messages)."""
    checks = []
    prose = _FENCE.sub(lambda f: re.sub(r"[^\n]", " ", f.group(0)), text)  # a "# ..." line of a code block is no heading
    for m in _CHECK.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        section = max([0, *(h.start() for h in _HEADING.finditer(prose, 0, m.start()))])
        context = _CHECK.sub("", text[section : m.start()])
        command, *rest = [s for s in m.group(1).strip().splitlines() if s.strip()] or [""]
        if not command.strip().startswith("calstudy "):
            raise ValueError(f"{doc}:{line}: a check's first line is a calstudy command, not {command.strip()!r}")
        try:
            assertions = tuple(parse_assertion(s) for s in rest)
        except ValueError as exc:
            raise ValueError(f"{doc}:{line}: {exc}") from None
        if not assertions:
            raise ValueError(f"{doc}:{line}: a check without assertions")
        checks.append(Check(doc, line, command.strip(), assertions, context))
    return checks


def resolve(data: Any, path: str) -> Any:
    """The value at ``path`` (syntax in the module docstring) in parsed JSON ``data``; KeyError if absent."""
    pos, value = 0, data
    while pos < len(path):
        m = _PATH_TOKEN.match(path, pos)
        if not m or (pos == 0 and path.startswith(".")):
            raise KeyError(f"cannot read path {path!r} at {path[pos:]!r}")
        key, index, quoted, field, wanted = m.groups()
        if key is not None or quoted is not None:
            name = key if key is not None else quoted
            if not isinstance(value, dict) or name not in value:
                raise KeyError(f"{path}: no key {name!r}")
            value = value[name]
        elif index is not None:
            if not isinstance(value, list) or not -len(value) <= int(index) < len(value):
                raise KeyError(f"{path}: no entry [{index}]")
            value = value[int(index)]
        else:
            found = [v for v in value if isinstance(v, dict) and str(v.get(field)) == wanted] if isinstance(value, list) else []
            if len(found) != 1:
                raise KeyError(f"{path}: {len(found)} entries with {field} = {wanted!r}, not one")
            value = found[0]
        pos = m.end()
    return value


def _normalise(text: str) -> str:
    return text.replace("\u2212", "-")


def quoted_in(written: str, text: str) -> bool:
    """Whether the number ``written`` appears in ``text`` as a number of its own (not inside a longer one)."""
    before = r"(?<![\d.])" if written[0] in "+-" else r"(?<![\d.\-])"
    return re.search(before + re.escape(written) + r"(?![\d])", _normalise(text)) is not None


@cache
def command_output(command: str) -> Any:
    """The JSON a ``calstudy`` command prints, run in this process."""
    from calstudy.cli import main

    argv = shlex.split(command)[1:]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = main(argv)
    if status != 0:
        raise AssertionError(f"`{command}` exited with status {status}")
    return json.loads(out.getvalue())


def failures(check: Check) -> list[str]:
    """What of ``check`` the current output of its command contradicts (empty: the check holds)."""
    data = command_output(check.command)
    problems = []
    for a in check.assertions:
        where = f"{check.id}: {a.path} {a.op} {a.written}"
        try:
            got = resolve(data, a.path)
        except KeyError as exc:
            problems.append(f"{where}: {exc}")
            continue
        if a.op == "contains":
            ok = isinstance(got, str) and a.value in got
        elif a.op in "<>":
            ok = isinstance(got, int | float) and not isinstance(got, bool) and (got < a.value if a.op == "<" else got > a.value)
        elif isinstance(a.value, float):
            ok = isinstance(got, int | float) and not isinstance(got, bool) and abs(got - a.value) <= a.tolerance * (1 + 1e-9)
            if ok and not quoted_in(a.written, check.context):
                problems.append(f"{where}: the doc's text before the check does not quote {a.written}")
                continue
        else:
            ok = got == a.value
        if not ok:
            problems.append(f"{where}: the command prints {got!r} (`{check.command}`)")
    return problems


def _all_checks() -> list[Check]:
    return [
        c for path in [README, *DOCS] for c in parse_checks(path.read_text(encoding="utf-8"), path.relative_to(REPO).as_posix())
    ]


CHECKS = _all_checks()


@pytest.mark.parametrize("check", CHECKS, ids=[c.id for c in CHECKS])
def test_quoted_figures_agree_with_the_current_output(check: Check) -> None:
    """Each check of a doc holds for what its command prints now, and its numbers are the doc's quotes."""
    assert failures(check) == []


def test_the_docs_hold_checks() -> None:
    """The figures docs keep are checked (a parse error of any check fails collection above)."""
    assert len(CHECKS) >= 10
    assert {c.doc for c in CHECKS} >= {"docs/model.md", "docs/validity.md", "docs/variants.md"}


# -- the checker itself ---------------------------------------------------------------------------------------

_PLANTED = """\
## Table 1

The least stable mode of the two-roller model has σ = {prose} 1/s at 30.5796 Hz.
<!-- check: calstudy eig two-roller --format json
     eigenvalues[2].growth_rate = {value}
     eigenvalues[2].frequency_hz = 30.5796
     validity.checks[name=contact].holds = true
     regime["roller 1"] contains "driven" -->
"""


def planted(prose: str = "−1.241175e−02", value: str = "-1.241175e-02", swap: tuple[str, str] = ("", "")) -> str:
    """The planted doc with the quote ``prose``, the checked ``value`` and ``swap = (old, new)`` replaced in it."""
    text = _PLANTED.format(prose=prose, value=value)
    return text.replace(*swap) if swap[0] else text


def test_the_checker_passes_a_true_quote() -> None:
    (check,) = parse_checks(planted(), "planted.md")
    assert failures(check) == []


@pytest.mark.parametrize(
    ("text", "complaint"),
    [
        (planted("-1.251175e-02", "-1.251175e-02"), "the command prints -0.0124117"),  # a wrong figure, quoted and checked
        (planted(prose="−1.24e−02"), "does not quote -1.241175e-02"),  # the check right, the prose another figure
        (planted("-1.2411e-02", "-1.2411e-02"), "the command prints"),  # rounds otherwise at the digits written
        (planted(swap=('contains "driven"', 'contains "drives"')), 'contains "drives"'),
        (planted(swap=("[name=contact].holds = true", "[name=contact].holds = false")), "holds = false"),
        (planted(swap=("[name=contact]", "[name=contactless]")), "0 entries"),
        (planted(swap=("frequency_hz = 30.5796", "frequency_hz < 30")), "frequency_hz < 30"),
    ],
    ids=["wrong-figure", "prose-differs", "rounds-otherwise", "string", "boolean", "missing-entry", "inequality"],
)
def test_the_checker_fails_on_a_planted_wrong_quote(text: str, complaint: str) -> None:
    (check,) = parse_checks(text, "planted.md")
    problems = failures(check)
    assert problems and any(complaint in p for p in problems), problems


def test_tolerances_and_paths() -> None:
    assert parse_assertion("a = 30.5796").tolerance == pytest.approx(5e-5)
    assert parse_assertion("a = -1.6e5").tolerance == pytest.approx(5e3)
    assert parse_assertion("a = 275").tolerance == pytest.approx(0.5)
    assert parse_assertion("a = 2.0 ± 1%").tolerance == pytest.approx(0.02)
    assert parse_assertion("a = 2.0 ± 1e-3").tolerance == pytest.approx(1e-3)
    data = {"a": [{"name": "x", "v": 1}, {"name": "y", "v": [2, 3]}], "b c": {"d": True}}
    assert resolve(data, "a[name=y].v[-1]") == 3
    assert resolve(data, '["b c"].d') is True
    with pytest.raises(KeyError):
        resolve(data, "a[2]")
    assert quoted_in("-0.0141", "σ = −0.0141 1/s") and not quoted_in("0.0141", "σ = −0.0141 1/s")
    assert not quoted_in("30.6", "at 30.61 Hz") and quoted_in("30.6", "near 30.6 Hz.")


@pytest.mark.parametrize(
    "comment",
    [
        "<!-- check: snakemake -n reports\n a = 1 -->",
        "<!-- check: calstudy eig two-roller --format json -->",
        "<!-- check: calstudy eig two-roller --format json\n a == 1 -->",
        "<!-- check: calstudy eig two-roller --format json\n a < true -->",
        "<!-- check: calstudy eig two-roller --format json\n a = yes -->",
    ],
)
def test_a_malformed_check_is_refused(comment: str) -> None:
    with pytest.raises(ValueError):
        parse_checks(comment, "planted.md")


# -- links and named files ------------------------------------------------------------------------------------

_LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)\)")


def _slug(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, blanks as hyphens."""
    text = re.sub(r"[`*_]", "", heading.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    text = _FENCE.sub("", path.read_text(encoding="utf-8"))
    return {_slug(m.group(1)) for m in re.finditer(r"^#{1,6} (.+)$", text, flags=re.M)}


def _documents_section() -> str:
    text = README.read_text(encoding="utf-8")
    assert "\n## Documents\n" in text, "README.md has a section 'Documents'"
    return text.split("\n## Documents\n", 1)[1].split("\n## ", 1)[0]


def test_readme_documents_exist() -> None:
    """Every document README.md's "Documents" list links to exists."""
    links = _LINK.findall(_documents_section())
    assert links, "README.md's Documents section lists documents"
    missing = [t for t in links if not (REPO / t.split("#")[0]).is_file()]
    assert missing == []


@pytest.mark.parametrize("doc", [README, *DOCS], ids=lambda p: p.relative_to(REPO).as_posix())
def test_relative_links_resolve(doc: Path) -> None:
    """Each relative link of README.md and docs/*.md names an existing file, and its #anchor a heading there."""
    text = _FENCE.sub("", doc.read_text(encoding="utf-8"))
    broken = []
    for target in _LINK.findall(text):
        if re.match(r"[a-z][a-z0-9+.-]*:", target):
            continue  # http:, https:, mailto:
        file, _, anchor = target.partition("#")
        path = (doc.parent / file).resolve() if file else doc
        if not path.exists():
            broken.append(target)
        elif anchor and path.suffix == ".md" and anchor not in _anchors(path):
            broken.append(target)
    assert broken == []


def _text_files() -> list[Path]:
    roots = ["docs", "src", "tests", "workflow", "scripts", "config", "profiles"]
    files = [README, REPO / "Snakefile"]
    for root in roots:
        files += [p for p in (REPO / root).rglob("*") if p.suffix in (".md", ".py", ".smk", ".yaml", ".sh", ".rst")]
    return [p for p in files if p.is_file()]


def test_every_docs_file_named_exists() -> None:
    """Every ``docs/<name>.md`` that README.md, the docs, the sources, tests or workflow name exists."""
    named = {
        (p.relative_to(REPO).as_posix(), m.group(0))
        for p in _text_files()
        for m in re.finditer(r"(?<![\w/.])docs/[\w.-]+\.md", p.read_text(encoding="utf-8"))
    }
    assert DOCS, "docs/*.md exist"
    missing = sorted((where, name) for where, name in named if not (REPO / name).is_file())
    assert missing == []


#: A worked example that adds files to the repository (docs/pipeline.md, "Adding a step"): its files
#: and commands do not exist until the reader makes them; tests/pipeline/test_adding_a_step.py runs it.
_EXAMPLE = re.compile(r"<!-- example -->.*?<!-- /example -->", re.S)


def _outside_examples(doc: Path) -> str:
    return _EXAMPLE.sub("", doc.read_text(encoding="utf-8"))


_REPO_PATH = re.compile(r"`((?:src|tests|scripts|workflow|config|profiles|docs)/[\w./-]+?)(?:::(\w+))?`")


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(REPO).as_posix())
def test_files_and_tests_a_doc_names_exist(doc: Path) -> None:
    """A repository file a doc names in backticks exists; a ``tests/…py::test_name`` names a test function there."""
    missing = []
    for m in _REPO_PATH.finditer(_outside_examples(doc)):
        path, test = m.group(1).rstrip("./"), m.group(2)
        if any(ch in path for ch in "<{*"):
            continue
        file = REPO / path
        if not file.exists():
            missing.append(path)
        elif test and not re.search(rf"^\s*def {test}\(", file.read_text(encoding="utf-8"), flags=re.M):
            missing.append(f"{path}::{test}")
    assert missing == []


def _output_patterns() -> list[str]:
    """The output paths the workflow declares (rules and the pipeline package), wildcards as ``*``."""
    found = set()
    for p in [*(REPO / "workflow" / "rules").glob("*.smk"), *(REPO / "src" / "calstudy" / "pipeline").rglob("*.py")]:
        for m in re.finditer(r"""["'f]((?:reports|results)/[^"'\s]+)["']""", p.read_text(encoding="utf-8")):
            found.add(re.sub(r"\{[^}]*\}", "*", m.group(1)))
    return sorted(found)


def test_reports_a_doc_points_to_are_pipeline_outputs() -> None:
    """A ``reports/…`` or ``results/…`` file a doc sends the reader to is one the workflow writes."""
    patterns = _output_patterns()
    unknown = []
    for doc in DOCS:
        for m in re.finditer(r"`((?:reports|results)/[\w./<>{}*-]+)`", _outside_examples(doc)):
            name = re.sub(r"<[^>]*>|\{[^}]*\}", "*", m.group(1)).rstrip("/")
            if not any(
                fnmatch.fnmatch(name, pat) or fnmatch.fnmatch(pat, name) or pat.startswith(name + "/") for pat in patterns
            ):
                unknown.append(f"{doc.name}: {m.group(1)}")
    assert unknown == []


def _shell_lines(text: str) -> list[str]:
    """The lines of a doc's code blocks (fenced, or indented by four blanks), continuations joined."""
    blocks = [m.group(1) for m in re.finditer(r"^```[^\n]*\n(.*?)^```", text, flags=re.S | re.M)]
    blocks += [m.group(0) for m in re.finditer(r"(?:^(?:    |\t)[^\n]*\n)+", _FENCE.sub("", text), flags=re.M)]
    return [line.strip() for block in blocks for line in block.replace("\\\n", " ").splitlines()]


def calstudy_commands(text: str) -> list[list[str]]:
    """The ``calstudy …`` commands of a doc's code blocks, as argument lists (shell loops and pipes cut off)."""
    commands = []
    for line in _shell_lines(text):
        if "${" in line or "calstudy " not in line:
            continue
        lexer = shlex.shlex(line, posix=True, punctuation_chars=";|&")
        lexer.whitespace_split, lexer.commenters = True, "#"
        try:
            tokens = list(lexer)
        except ValueError:  # an open quote: a Python string that mentions calstudy
            continue
        for i, token in enumerate(tokens):
            if Path(token).name == "calstudy" and (i == 0 or tokens[i - 1] in (";", "|", "&&", "do", "then", "time")):
                end = next((j for j in range(i + 1, len(tokens)) if tokens[j] in (";", "|", "&&", "||", "&")), len(tokens))
                commands.append(tokens[i + 1 : end])
    return commands


def refused_commands(text: str) -> list[str]:
    """The ``calstudy …`` commands of ``text``'s code blocks that today's command line refuses (parsed, not run)."""
    from calstudy.cli import build_parser

    refused = []
    for argv in calstudy_commands(text):
        err = io.StringIO()
        try:
            with contextlib.redirect_stderr(err):
                build_parser().parse_args(argv)
        except SystemExit as exc:
            if exc.code:
                refused.append(f"calstudy {shlex.join(argv)}: {err.getvalue().strip().splitlines()[-1]}")
    return refused


@pytest.mark.parametrize("doc", DOCS, ids=lambda p: p.relative_to(REPO).as_posix())
def test_calstudy_commands_of_a_doc_parse(doc: Path) -> None:
    """Every ``calstudy …`` command in a doc's code blocks is accepted by today's command line."""
    assert refused_commands(_outside_examples(doc)) == []


def test_a_stale_command_is_refused() -> None:
    """The parser check sees a command whose arguments changed, inside a loop and after a pipe too."""
    text = """```sh
for m in a b; do calstudy run coincidence_summary results/coincidence/$m.nc --md x.md; done
echo x | .venv/bin/calstudy eig two-roller --format yaml   # a comment
```

    calstudy eig two-roller --format json
"""
    assert [c[:2] for c in calstudy_commands(text)] == [
        ["run", "coincidence_summary"],
        ["eig", "two-roller"],
        ["eig", "two-roller"],
    ]
    assert len(refused_commands(text)) == 2
