"""The variant registry: refusals by name, order of application, pairs that are not combined."""

from __future__ import annotations

import pytest

from calstudy.physics.parameters import ParameterError
from calstudy.physics.variants import UNSUPPORTED_PAIRS, VARIANTS, canonical, combination_problem, variant_model


def test_unknown_and_repeated_variants_are_refused_by_name() -> None:
    with pytest.raises(ParameterError, match=r"variant.*no-such"):
        canonical(["no-such"])
    with pytest.raises(ParameterError, match="printed-eq13"):
        canonical(["printed-eq13", "printed-eq13"])


def test_order_of_application_is_the_registry_order() -> None:
    names = list(VARIANTS)
    assert canonical(reversed(names[:3])) == tuple(names[:3])
    model = variant_model("two-roller", ["printed-eq21", "printed-eq13"])
    assert model.variants == ("printed-eq13", "printed-eq21")


def test_same_slot_and_unsupported_pairs_are_refused_with_their_reason() -> None:
    for pair, reason in UNSUPPORTED_PAIRS.items():
        problem = combination_problem("two-roller", sorted(pair))
        assert problem is not None and reason in problem
        with pytest.raises(ParameterError, match="variant"):
            variant_model("two-roller", sorted(pair))
    # a variant that does not apply to the model names the model
    assert "single-slip" in (combination_problem("two-roller", ["printed-eq9a"]) or "")
