"""File input/output (NetCDF datasets, Rerun recordings).

Kept apart from the physics: everything else in :mod:`calstudy` is pure
functions and small classes without file I/O. Workflow scripts call these.
"""
