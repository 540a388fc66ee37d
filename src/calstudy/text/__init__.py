"""Text layer: every sentence the report and the summaries print.

Templates filled with the numbers and flags the studies return; the only place where report
wording lives (and ``tests/text/test_text.py`` the only test that asserts it). May import:
``calstudy.physics``, ``calstudy.numerics``, ``calstudy.data``, ``calstudy.studies``.

* :mod:`calstudy.text.templates` — every sentence as a named template, and :func:`~calstudy.text.templates.render`;
* :mod:`calstudy.text.claims` — the paper's claims: statement, source, evidence from a
  :class:`~calstudy.studies.claims.Claim`;
* :mod:`calstudy.text.report` — section titles, intros, summary, findings, provenance lines, and the
  lines the workflow steps write (``regenerate_line``, ``beyond_case_line``);
* :mod:`calstudy.text.verification`, :mod:`~calstudy.text.beyond`, :mod:`~calstudy.text.scan`,
  :mod:`~calstudy.text.mechanism` — the Markdown summaries of the nonlinear stage
  (all four re-exported by :mod:`calstudy.text.summaries`);
* :mod:`calstudy.text.formatting` — number formatting shared by them.
"""
