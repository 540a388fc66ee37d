"""Panels of the nonlinear-stage figures: each function draws one thing on one axes.

A panel is a function ``(ax, dataset, ...) -> None``; the figures of
:mod:`calstudy.presentation.figures_nonlinear` only lay them out. Nothing here computes
physics: the panels show the stored numbers.

One module per study, every panel importable from here too:

* verification table (:func:`calstudy.studies.verification.verify`, several models
  concatenated along ``row``), :mod:`calstudy.presentation.panels_verification`:
  :func:`verification_growth_rate_panel`, :func:`verification_absolute_panel`,
  :func:`verification_relative_panel`, :func:`verification_frequency_panel`;
* runs past the linear range (:func:`calstudy.studies.beyond.amplitude_study`), per
  excited mode, :mod:`calstudy.presentation.panels_beyond`: :func:`envelope_panel`,
  :func:`modal_amplitude_panel`, :func:`contact_panel`;
* random stability scans (:func:`calstudy.studies.scan.random_stability_scan`),
  :mod:`calstudy.presentation.panels_scan`: :func:`scan_parameter_panel`, :func:`scan_slip_panel`.

Data artists carry a ``gid`` (e.g. ``"sigma:two-roller:decaying"``, ``"failing"``,
``"envelope:<amplitude index>"``, ``"scan:<class>"``) so that the plotted numbers can be
read back and checked. Colours, sizes and line styles come from
:mod:`calstudy.presentation.style`.

Examples
--------
>>> import numpy as np, xarray as xr
>>> from matplotlib.figure import Figure
>>> ds = xr.Dataset({"omega1": ("sample", [100.0, 200.0]), "omega2": ("sample", [100.0, 100.0]),
...                  "kby": ("sample", [1e9, 1e10]), "flutter": ("sample", np.array([1, 0], np.int8)),
...                  "divergence": ("sample", np.array([0, 0], np.int8)), "marginal": ("sample", np.array([0, 1], np.int8))})
>>> ax = Figure().add_subplot()
>>> scan_parameter_panel(ax, ds)
>>> [c.get_gid() for c in ax.collections]
['scan:marginal', 'scan:flutter']
"""

from __future__ import annotations

from calstudy.presentation.panels_beyond import beyond_legend_handles, contact_panel, envelope_panel, modal_amplitude_panel
from calstudy.presentation.panels_scan import scan_parameter_panel, scan_slip_panel
from calstudy.presentation.panels_verification import (
    LOG_FLOOR,
    VerificationRows,
    verification_absolute_panel,
    verification_frequency_panel,
    verification_growth_rate_panel,
    verification_relative_panel,
)

__all__ = [
    "LOG_FLOOR",
    "VerificationRows",
    "beyond_legend_handles",
    "contact_panel",
    "envelope_panel",
    "modal_amplitude_panel",
    "scan_parameter_panel",
    "scan_slip_panel",
    "verification_absolute_panel",
    "verification_frequency_panel",
    "verification_growth_rate_panel",
    "verification_relative_panel",
]
