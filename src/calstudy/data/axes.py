"""Parameter axes: keys moved together on a linear or log axis, declared once for sweeps, search boxes and scans.

A study varies a model's parameters along *axes*: each axis sets one or several parameter keys
together, to its value (absolute, SI) or to its value times each key's base value
(``relative``), on a ``linear`` or ``log`` scale. The one type :class:`Axis` serves

* a sweep (:class:`SweepSpec`, one or two axes): the axis's ``values`` are its grid;
* a search box (:mod:`calstudy.studies.valid_search`): a dimension sampled between its two
  ends, its ``values`` (:meth:`Axis.from_unit`, :meth:`Axis.to_unit`);
* a random scan (:mod:`calstudy.studies.scan`): one key's range.

The one parser :func:`axes_from_config` reads them from the configuration in either layout
(:data:`SWEEP_AXIS`: ``start``/``stop``/``num``, a grid; :data:`BOX_DIMENSION`: ``low``/``high``,
a range), checking keys, spacing, ends and names with the config location in every message;
:func:`sweep_spec_from_config` and :func:`box_from_config` are its two entries. A sweep is stored
with its datasets (the ``sweep_spec`` attribute, :meth:`SweepSpec.to_dict`), a box as
``search_box`` (:meth:`Axis.range_dict`).

Examples
--------
>>> axis = Axis.between("kby_scale", ("kby",), 0.1, 10.0, num=3, spacing="log", relative=True)
>>> axis.values.tolist(), axis.overrides({"kby": 8.5e11}, 2.0)["kby"].item()
([0.1, 1.0, 10.0], 1700000000000.0)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from calstudy.physics.models import NipModel, get_model
from calstudy.physics.parameters import ParameterError, Parameters

__all__ = [
    "BOX_DIMENSION",
    "SPACINGS",
    "SWEEP_AXIS",
    "Axis",
    "AxisForm",
    "SweepSpec",
    "axes_from_config",
    "box_from_config",
    "sweep_spec_from_config",
]

#: The scales an axis can have.
SPACINGS = ("linear", "log")


@dataclass(frozen=True)
class Axis:
    """Parameter keys moved together on a linear or log axis.

    Attributes
    ----------
    name
        Identifier of the axis (a sweep's dimension name, e.g. ``d_scale``; a box's dimension).
    keys
        Parameter keys set along the axis (several: moved together).
    values
        The axis's values: a sweep's grid; a range (search box, scan): its two ends.
    relative
        True: each key's value is its base value times the axis value.
    long_name, units
        Description of the axis values.
    spacing
        ``linear`` or ``log``.
    """

    name: str
    keys: tuple[str, ...]
    values: np.ndarray
    relative: bool
    long_name: str
    units: str
    spacing: str

    @classmethod
    def between(
        cls,
        name: str,
        keys: Sequence[str],
        start: float,
        stop: float,
        *,
        num: int = 2,
        spacing: str = "linear",
        relative: bool = False,
        long_name: str = "",
        units: str = "1",
    ) -> Axis:
        """An axis of ``num`` values from ``start`` to ``stop`` (``num = 2``: the range itself)."""
        return cls(name, tuple(keys), _grid(start, stop, num, spacing), relative, long_name or name, units, spacing)

    @property
    def start(self) -> float:
        """The first value (a range's low end, a sweep's ``start``)."""
        return float(self.values[0])

    @property
    def stop(self) -> float:
        """The last value (a range's high end, a sweep's ``stop``)."""
        return float(self.values[-1])

    @property
    def log(self) -> bool:
        """Whether the axis is logarithmic."""
        return self.spacing == "log"

    def to_unit(self, values: np.ndarray) -> np.ndarray:
        """Map axis values to ``[0, 1]`` (``start`` to ``stop``; uniform in the logarithm on a log axis)."""
        if self.log:
            return (np.log(values) - math.log(self.start)) / (math.log(self.stop) - math.log(self.start))
        return (values - self.start) / (self.stop - self.start)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map ``[0, 1]`` to axis values (inverse of :meth:`to_unit`)."""
        if self.log:
            return np.exp(math.log(self.start) + u * (math.log(self.stop) - math.log(self.start)))
        return self.start + u * (self.stop - self.start)

    def overrides(self, base: Mapping[str, Any], value: Any) -> dict[str, Any]:
        """The keys' values at axis value ``value`` (an array or a scalar): ``base[key] · value``
        for a relative axis (``base``: the base parameters), else ``value`` itself."""
        v = np.asarray(value)
        return {key: base[key] * v if self.relative else v for key in self.keys}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (the layout of one entry of ``sweep_spec["axes"]``)."""
        return {
            "name": self.name,
            "keys": list(self.keys),
            "relative": self.relative,
            "long_name": self.long_name,
            "units": self.units,
            "spacing": self.spacing,
            "values": np.asarray(self.values, float).tolist(),
        }

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Axis:
        """Inverse of :meth:`to_dict` (``KeyError``/``TypeError``/``ValueError`` on a malformed entry)."""
        spacing = str(d["spacing"])
        if spacing not in SPACINGS:
            raise ValueError(f"spacing = {spacing!r}: 'linear' or 'log'")
        return cls(
            name=str(d["name"]),
            keys=tuple(str(k) for k in d["keys"]),
            values=np.asarray(d["values"], float),
            relative=bool(d["relative"]),
            long_name=str(d["long_name"]),
            units=str(d["units"]),
            spacing=spacing,
        )

    def range_dict(self) -> dict[str, Any]:
        """The config form of a range (a search box's dimension; the ``search_box`` attribute)."""
        return {"keys": list(self.keys), "low": self.start, "high": self.stop, "spacing": self.spacing, "relative": self.relative}


@dataclass(frozen=True)
class SweepSpec:
    """A declared sweep: model, base parameters, one or two axes."""

    name: str
    model: str
    base: dict[str, float]
    axes: tuple[Axis, ...]

    @property
    def shape(self) -> tuple[int, ...]:
        """Grid shape."""
        return tuple(len(a.values) for a in self.axes)

    def parameters_at(self, values: Sequence[np.ndarray | float]) -> Parameters:
        """Parameters at axis values (arrays of one shape, or scalars)."""
        model = get_model(self.model)
        base = model.parameters(self.base)
        overrides = dict(self.base)
        for axis, value in zip(self.axes, values, strict=True):
            overrides.update(axis.overrides(base, value))
        return model.parameters(overrides)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready mapping (the ``sweep_spec`` attribute)."""
        return {"name": self.name, "model": self.model, "base": self.base, "axes": [a.to_dict() for a in self.axes]}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> SweepSpec:
        """Inverse of :meth:`to_dict`."""
        return cls(
            name=str(d["name"]),
            model=str(d["model"]),
            base=dict(d["base"]),
            axes=tuple(Axis.from_dict(a) for a in d["axes"]),
        )


# -- the one parser ------------------------------------------------------------------------------


@dataclass(frozen=True)
class AxisForm:
    """How a config layout writes an axis.

    Attributes
    ----------
    start, stop
        The names of its ends.
    spacing, relative
        Their defaults.
    grid
        True: ``num`` values from ``start`` to ``stop`` (a sweep; the name an optional field,
        default the keys joined by ``_``); False: a range with ``start < stop`` (the name the
        entry's key in a mapping).
    """

    start: str
    stop: str
    spacing: str
    relative: bool
    grid: bool


#: A sweep's axis: ``{name, keys, relative, start, stop, num, spacing, long_name, units}`` (``sweeps.<name>.axes``).
SWEEP_AXIS = AxisForm("start", "stop", "linear", False, True)
#: A search box's dimension: ``name: {keys, low, high, spacing, relative}`` (``validity.search.boxes.<model>``).
BOX_DIMENSION = AxisForm("low", "high", "log", True, False)


def _grid(start: float, stop: float, num: int, spacing: str) -> np.ndarray:
    return np.geomspace(start, stop, num) if spacing == "log" else np.linspace(start, stop, num)


def axes_from_config(
    model: NipModel, entries: Sequence[Mapping[str, Any]] | Mapping[str, Mapping[str, Any]], where: str, form: AxisForm
) -> tuple[Axis, ...]:
    """Parse and check axes of ``model`` written in the config layout ``form``.

    Parameters
    ----------
    model
        The model whose keys the axes set.
    entries
        A list (entry ``i`` at ``where[i]``) or a mapping name -> entry (at ``where.<name>``).
    where
        Config location of ``entries``, for the messages.
    form
        :data:`SWEEP_AXIS` or :data:`BOX_DIMENSION`.

    Raises
    ------
    ValueError
        With the config location (e.g. ``sweeps.<name>.axes[i].<field>``), the value and what is
        allowed: no or unknown keys, a key set by two axes, a missing or non-finite end, ``num < 1``,
        an unknown spacing, a log axis reaching 0, a range with ``low >= high``, a name that is
        not an identifier, is a parameter key or is used twice.
    """
    known = {s.key: s for s in model.specs}
    if isinstance(entries, Mapping):
        items = [(f"{where}.{name}", f"{where}.{name}", str(name), entry) for name, entry in entries.items()]
    else:
        items = [(f"{where}[{i}]", f"{where}[{i}].name", None, entry) for i, entry in enumerate(entries)]
    axes: list[Axis] = []
    setter: dict[str, str] = {}  # key -> location of the axis that sets it
    names: set[str] = set()
    for at, name_at, name, entry in items:
        keys = tuple(str(k) for k in entry.get("keys") or [])
        if not keys:
            raise ValueError(f"{at}.keys = [] is not allowed: at least one parameter key")
        for key in keys:
            if key not in known:
                raise ValueError(
                    f"{at}.keys = {key!r} is not allowed: not a parameter key of model {model.name!r}; "
                    f"known keys: {', '.join(sorted(known))}"
                )
            if key in setter:
                raise ValueError(f"{at}.keys = {key!r} is not allowed: the key is already set by {setter[key]}")
            setter[key] = at
        ends = []
        for field in (form.start, form.stop):
            if field not in entry:
                raise ValueError(f"{at}.{field} is missing: the axis needs {form.start} and {form.stop}")
            value = float(entry[field])
            if not math.isfinite(value):
                raise ValueError(f"{at}.{field} = {value!r} is not allowed: must be a finite number")
            ends.append(value)
        start, stop = ends
        num = int(entry.get("num", 2)) if form.grid else 2
        if num < 1:
            raise ValueError(f"{at}.num = {num} is not allowed: num must be >= 1")
        spacing = str(entry.get("spacing", form.spacing))
        if spacing not in SPACINGS:
            raise ValueError(f"{at}.spacing = {spacing!r} is not allowed: 'linear' or 'log'")
        if not form.grid and not start < stop:
            raise ValueError(f"{at}.{form.start} = {start!r} is not allowed: {form.start} < {form.stop} = {stop!r}")
        if spacing == "log":
            for field, value in ((form.start, start), (form.stop, stop)):
                if not value > 0:
                    raise ValueError(f"{at}.{field} = {value} is not allowed: log spacing needs values > 0")
        relative = bool(entry.get("relative", form.relative))
        name = name if name is not None else str(entry.get("name") or "_".join(keys))
        if not name.isidentifier():
            raise ValueError(f"{name_at} = {name!r} is not allowed: an axis name must be an identifier")
        if name in known:
            raise ValueError(
                f"{name_at} = {name!r} is not allowed: axis names must differ from parameter keys "
                f"(a grid stores every parameter as a variable); e.g. {name + ('_scale' if relative else '_value')!r}"
            )
        if name in names:
            raise ValueError(f"{name_at} = {name!r} is not allowed: axis names must differ")
        names.add(name)
        default_long_name = f"{'/'.join(keys)} relative to base" if relative else "/".join(keys)
        axes.append(
            Axis(
                name=name,
                keys=keys,
                values=_grid(start, stop, num, spacing) if form.grid else np.array([start, stop]),
                relative=relative,
                long_name=str(entry.get("long_name") or default_long_name),
                units=str(entry.get("units") or ("1" if relative else known[keys[0]].unit)),
                spacing=spacing,
            )
        )
    return tuple(axes)


def _where(name: str, i: int | None, field: str) -> str:
    return f"sweeps.{name}" + (f".axes[{i}]" if i is not None else "") + (f".{field}" if field else "")


def sweep_spec_from_config(
    name: str, entry: Mapping[str, Any], base: Mapping[str, float] | None = None, *, check_points: bool = True
) -> SweepSpec:
    """Parse a sweep entry of the config and check every grid point's parameters.

    Parameters
    ----------
    name
        The sweep's key under ``sweeps:``.
    entry
        ``{"model", "parameters" (optional), "axes": [{"name", "keys", "relative", "start", "stop",
        "num", "spacing" (linear|log), "long_name", "units"}]}`` (:data:`SWEEP_AXIS`).
    base
        The model's base overrides (``models.<model>`` of the config); ``entry["parameters"]``
        is merged over them.
    check_points
        False: check the corners' keys only, not every grid point (for a caller that checks them
        itself while it evaluates them, as :func:`calstudy.studies.sweep.grid_dataset` does).

    Raises
    ------
    ValueError
        With the config location (``sweeps.<name>.axes[i].<field>``), the value and what is allowed.
    """
    try:
        model = get_model(str(entry.get("model")))
    except ParameterError as exc:
        raise ValueError(f"{_where(name, None, 'model')}: {exc}") from None
    merged = {**dict(base or {}), **dict(entry.get("parameters") or {})}
    try:
        model.parameters(merged)
    except ParameterError as exc:
        raise ValueError(f"{_where(name, None, 'parameters')}: {exc}") from None
    raw_axes = entry.get("axes") or []
    if not 1 <= len(raw_axes) <= 2:
        raise ValueError(f"{_where(name, None, 'axes')} = {len(raw_axes)} axes is not allowed: one or two axes")
    axes = axes_from_config(model, raw_axes, _where(name, None, "axes"), SWEEP_AXIS)
    spec = SweepSpec(name=name, model=model.name, base=merged, axes=axes)
    if not check_points:
        return spec
    # check every point of the grid (ends suffice for monotone single-key checks, but keys interact)
    mesh = np.meshgrid(*[a.values for a in spec.axes], indexing="ij")
    try:
        spec.parameters_at([m.ravel() for m in mesh])
    except ParameterError as exc:
        i = next((j for j, a in enumerate(spec.axes) if exc.key in a.keys), None)
        field = "start/stop" if i is not None else "parameters"
        raise ValueError(f"{_where(name, i, field)}: {exc}") from None
    return spec


def box_from_config(
    model_name: str, box: Mapping[str, Mapping[str, Any]], where: str = "validity.search.boxes"
) -> dict[str, Axis]:
    """Parse and check a model's search box (``name -> {keys, low, high, spacing, relative}``, :data:`BOX_DIMENSION`).

    Raises
    ------
    ValueError
        Naming ``where.<model>.<name>.<field>``, the value and what is allowed.
    """
    if not box:
        raise ValueError(f"{where}.{model_name} = {{}} is not allowed: at least one dimension")
    axes = axes_from_config(get_model(model_name), box, f"{where}.{model_name}", BOX_DIMENSION)
    return {a.name: a for a in axes}
