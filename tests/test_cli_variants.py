"""``calstudy eig MODEL --variant NAME`` and ``calstudy variants`` (issue 9; JSON contract in CONTRACTS.md)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from calstudy.cli import main
from calstudy.numerics.variant_linear import variant_eigenanalysis
from calstudy.physics.variants import VARIANTS, variant_model


def _json(capsys, *argv: str) -> dict:
    assert main(list(argv)) == 0
    return json.loads(capsys.readouterr().out)


def test_variants_json_is_the_contract(capsys):
    payload = _json(capsys, "variants", "--format", "json")
    assert set(payload) == {"variants"}
    rows = payload["variants"]
    assert [r["name"] for r in rows] == list(VARIANTS)
    for row in rows:
        assert set(row) == {"name", "description", "erratum"}
        assert isinstance(row["description"], str) and row["description"]
        assert row["erratum"] is None or row["erratum"].startswith("E")
    assert {r["name"]: r["erratum"] for r in rows}["elastic-recovery"] is None


def test_variants_table_lists_one_line_each(capsys):
    assert main(["variants"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(VARIANTS)
    assert all(line.split()[0] == name for line, name in zip(lines, VARIANTS, strict=True))


def test_eig_with_variants_reports_them_and_their_eigenvalues(capsys):
    """The JSON gains the variants in application order; its eigenvalues are variant_eigenanalysis's."""
    payload = _json(capsys, "eig", "two-roller", "--variant", "printed-bedding", "--variant", "printed-eq13", "--format", "json")
    assert payload["model"] == "two-roller"
    assert payload["variants"] == ["printed-eq13", "printed-bedding"]
    model = variant_model("two-roller", ["printed-eq13", "printed-bedding"])
    expected = variant_eigenanalysis(model, model.parameters()).table()
    got = [(r["growth_rate"], r["frequency_hz"]) for r in payload["eigenvalues"]]
    np.testing.assert_allclose(got, [(r["growth_rate"], r["frequency_hz"]) for r in expected], rtol=1e-12)
    faithful = _json(capsys, "eig", "two-roller", "--format", "json")
    assert faithful["variants"] == []
    assert [r["frequency_hz"] for r in faithful["eigenvalues"]] != [r["frequency_hz"] for r in payload["eigenvalues"]]
    assert "validity" in payload and payload["validity"]["checks"]


def test_eig_printed_speed_changes_the_default_speed(capsys):
    payload = _json(capsys, "eig", "single-stick", "--variant", "printed-speed", "--format", "json")
    assert payload["parameters"]["v"] == 800.0


def test_eig_table_names_the_variants(capsys):
    assert main(["eig", "two-roller", "--variant", "elastic-recovery"]) == 0
    assert "variants: elastic-recovery" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "value"),
    [
        (["eig", "two-roller", "--variant", "printed-eq99"], "printed-eq99"),
        (["eig", "single-slip", "--variant", "printed-eq13"], "printed-eq13"),
        (["eig", "two-roller", "--variant", "printed-eq13", "--variant", "printed-eq13"], "printed-eq13"),
    ],
)
def test_bad_variant_exits_nonzero_naming_variant_and_value(capsys, argv, value):
    assert main(argv) != 0
    err = capsys.readouterr().err
    assert "variant" in err and value in err
