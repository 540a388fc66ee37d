"""Named alternative formulations of the nip models: the paper's printed forms and open choices (issue 9).

The faithful models (:mod:`calstudy.physics.models`) are the defaults and are never changed by
anything here. A *variant* is a named change of one formulation *slot* of a model (the tilt of
the line of centres, the bedding law, the measure of the nip integrals, the roller's spin, ...):
either an erratum of ``docs/errata.md`` taken as printed, or one of the modelling choices the
paper leaves open. ``docs/variants.md`` gives, for each, the equation it changes and the test
that checks it.

Each variant lives in a module of its own, ``calstudy.physics.variants.<module>``, which defines
``build(model: NipModel) -> NipModel``: the given model (faithful, or already changed by other
variants) with this variant's change applied. This registry holds only data and imports the
variant modules lazily, by name, so that a pipeline job depends on the source of exactly the
variants it evaluates (:func:`variant_sources`): editing one variant reruns only its jobs.

Two variants combine when both apply to the model and they change different slots; they are
applied in the registry's order (printed forms first, then the open choices, the dynamic ones
last), whatever order they are given in.

Examples
--------
>>> from calstudy.physics.variants import VARIANTS, combination_problem
>>> VARIANTS["printed-eq13"].erratum
'E3'
>>> combination_problem("two-roller", ["printed-eq13", "printed-eq21"]) is None
True
"""

from __future__ import annotations

import importlib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from calstudy.physics.models import MODELS, NipModel, get_model
from calstudy.physics.parameters import ParameterError

__all__ = [
    "UNSUPPORTED_PAIRS",
    "VARIANTS",
    "Variant",
    "canonical",
    "combination_problem",
    "get_variant",
    "variant_model",
    "variant_module",
]

_TWO = ("two-roller", "two-roller-stick")
_SLIP = ("single-slip", "two-roller")
_ALL = tuple(MODELS)


@dataclass(frozen=True)
class Variant:
    """One named alternative formulation.

    Attributes
    ----------
    name
        What users type (``--variant NAME``, ``variants:`` in config).
    description
        One line: what the variant computes instead of the faithful form.
    erratum
        The entry of ``docs/errata.md`` it takes as printed (``"E3"``), or ``None`` for an
        open modelling choice.
    equation
        The equation or passage of the paper it changes, e.g. ``"Eq. (13)"``.
    module
        The module under ``calstudy.physics.variants`` that implements it.
    models
        The models it applies to.
    slot
        The formulation slot it changes; two variants with the same slot do not combine.
    """

    name: str
    description: str
    erratum: str | None
    equation: str
    module: str
    models: tuple[str, ...]
    slot: str


_ENTRIES = (
    Variant(
        "printed-speed",
        "paper speed v = 800 m/s as printed in Sec. 2 (not Table 1's 800 m/min)",
        "E1",
        "Sec. 2",
        "printed_speed",
        _ALL,
        "speed",
    ),
    Variant(
        "printed-eq9a",
        "sticking-point damping f_d of Eq. (9a) as printed instead of the derived form",
        "E2",
        "Eq. (9a)",
        "printed_eq9a",
        ("single-slip",),
        "closed_form_damping",
    ),
    Variant(
        "printed-eq13",
        "tilt of the line of centres with the printed sign, sin α0 = (x1 - x2)/D",
        "E3",
        "Eq. (13)",
        "printed_eq13",
        _TWO,
        "tilt",
    ),
    Variant(
        "printed-eq15",
        "paper thickness in the angles with the printed signs of α0, parenthesis after the r1 term (Eq. (15))",
        "E4",
        "Eq. (15)",
        "printed_eq15",
        _TWO,
        "thickness",
    ),
    Variant(
        "printed-bedding",
        "bedding law F_bn = -k_by (h - h0) as printed in Sec. 3, with the stated e_n",
        "E5",
        "Sec. 3",
        "printed_bedding",
        _ALL,
        "bedding",
    ),
    Variant(
        "printed-eq21",
        "nip integrals with the printed measure r1 cos(α1) dα1 instead of ds",
        "E6",
        "Eq. (21)",
        "printed_eq21",
        _TWO,
        "measure",
    ),
    Variant(
        "printed-eq30",
        "coupling f_k3 of Eq. (30) with the printed (opposite) sign",
        "E7",
        "Eq. (30)",
        "printed_eq30",
        ("single-stick",),
        "closed_form_coupling",
    ),
    Variant(
        "printed-eq17b",
        "lower roller's centre velocity with the printed + ẏ2 e_y",
        "E8",
        "Eq. (17b)",
        "printed_eq17b",
        ("two-roller",),  # the sticking models do not depend on the centre velocities (Eq. (27))
        "lower_velocity",
    ),
    Variant(
        "horizontal-tangent",
        "paper travels along the global horizontal e_x, not perpendicular to the line of centres",
        "E10",
        "Eq. (18)",
        "horizontal_tangent",
        _TWO,
        "tangent",
    ),
    Variant(
        "elastic-recovery",
        "the paper recovers elastically past the narrowest point instead of leaving the rollers",
        None,
        "Sec. 2 (truncation at the narrowest point)",
        "elastic_recovery",
        _ALL,
        "exit",
    ),
    Variant(
        "free-spin",
        "the upper roller spins freely: its rotation is a degree of freedom with torque balance",
        None,
        "Sec. 3 (prescribed spin)",
        "free_spin",
        _SLIP,
        "spin",
    ),
    Variant(
        "transit-lag",
        "nip forces lagged by the paper's transit time through the nip (no quasi-stationary nip)",
        None,
        "Sec. 2 (quasi-stationary nip)",
        "transit_lag",
        _ALL,
        "lag",
    ),
)

#: Every variant by name, in the order they are applied.
VARIANTS: dict[str, Variant] = {v.name: v for v in _ENTRIES}


#: Pairs of variants that change different slots but are not combined, with the reason.
UNSUPPORTED_PAIRS: dict[frozenset[str], str] = {
    frozenset({"free-spin", "transit-lag"}): (
        "delaying the free roller's friction torque closes a feedback loop with |∂Γ/∂θ̇| τ / J ≈ 90 at Table 1, "
        "whose roots lie beyond what the delay route's continuation and collocation resolve (docs/variants-dynamic.md)"
    ),
}


def get_variant(name: str) -> Variant:
    """The variant called ``name``; :class:`ParameterError` naming it otherwise."""
    try:
        return VARIANTS[name]
    except KeyError:
        raise ParameterError("variant", name, f"variant must be one of {', '.join(VARIANTS)}") from None


def canonical(names: Iterable[str]) -> tuple[str, ...]:
    """``names`` checked, without repeats, in the registry's (application) order."""
    given = [get_variant(n).name for n in names]
    if len(set(given)) != len(given):
        dup = next(n for n in given if given.count(n) > 1)
        raise ParameterError("variant", dup, "each variant may be given once")
    order = list(VARIANTS)
    return tuple(sorted(given, key=order.index))


def combination_problem(model: str, names: Sequence[str]) -> str | None:
    """Why ``names`` cannot be applied together to ``model``, or ``None`` if they can."""
    get_model(model)
    chosen = [get_variant(n) for n in canonical(names)]
    for v in chosen:
        if model not in v.models:
            return f"{v.name} does not apply to {model} (it changes {v.equation} of {', '.join(v.models)})"
    slots: dict[str, str] = {}
    for v in chosen:
        if v.slot in slots:
            return f"{slots[v.slot]} and {v.name} change the same part of the model ({v.slot})"
        slots[v.slot] = v.name
    given = {v.name for v in chosen}
    for pair, reason in UNSUPPORTED_PAIRS.items():
        if pair <= given:
            a, b = sorted(pair, key=list(VARIANTS).index)
            return f"{a} and {b} are not combined: {reason}"
    return None


def variant_module(name: str) -> str:
    """Dotted name of the module that implements variant ``name`` (the pipeline's source dependency)."""
    return f"{__name__}.{get_variant(name).module}"


def variant_model(model: str | NipModel, names: Sequence[str]) -> NipModel:
    """``model`` with the variants ``names`` applied (in registry order); the faithful model for none.

    The returned model keeps the base model's ``name`` (its parameters are the base model's,
    plus any the variants add) and records the variants applied, in order, in its attribute
    ``variants`` (a tuple of names; the faithful models have none).

    Raises
    ------
    ParameterError
        Naming the variant that is unknown, repeated, not applicable to the model or in
        conflict with another one.
    """
    base = get_model(model) if isinstance(model, str) else model
    applied = tuple(getattr(base, "variants", ()))
    names = canonical(names)
    problem = combination_problem(base.name, (*applied, *names))
    if problem is not None:
        raise ParameterError("variant", "+".join(names), problem)
    if applied and list(canonical((*applied, *names)))[: len(applied)] != list(applied):
        raise ParameterError("variant", "+".join(names), f"apply these before {'+'.join(applied)} (registry order)")
    out = base
    for name in names:
        out = importlib.import_module(variant_module(name)).build(out)
        if tuple(getattr(out, "variants", ())) != (*applied, *names[: names.index(name) + 1]):
            raise RuntimeError(f"{variant_module(name)}.build must record the variant in the model's `variants`")
    return out
