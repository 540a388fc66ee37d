"""NetCDF4 datasets with units and provenance, written atomically.

Every dataset calstudy writes carries ``units`` and ``long_name`` on every
variable and coordinate (CF style, from :mod:`calstudy.data.schema`) and the global attributes
``calstudy_version``, ``config_sha256``, ``history`` and the versions of the
packages that produced it. Complex values are not allowed (NetCDF4 has no
complex type): store real and imaginary parts as separate variables.

A failed write leaves no file behind: the dataset goes to a temporary file
in the target directory first and is renamed into place.

A damaged file (truncated by a crash or a full disk, or not NetCDF4 at all) is
refused by name: :func:`read_dataset` raises :class:`DamagedDatasetError`, and
:func:`damaged_datasets` finds truncated files without reading them (the HDF5
superblock's end-of-file address against the file's size), so the workflow can
stop before any job starts and Snakemake deletes nothing.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import os
import sys
from collections.abc import Iterable, Iterator, Mapping
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from calstudy import __version__
from calstudy.data.atomic import atomic_path
from calstudy.data.schema import KIND_ATTRIBUTE, DatasetFormatError, check_dataset, set_attributes

__all__ = [
    "PACKAGES",
    "DamagedDatasetError",
    "add_provenance",
    "check_cf",
    "config_sha256",
    "damage",
    "damaged_datasets",
    "open_dataset",
    "package_versions",
    "read_dataset",
    "write_dataset",
]

PACKAGES = ("numpy", "scipy", "numba", "xarray", "netCDF4", "matplotlib", "rerun-sdk", "snakemake")


def package_versions() -> dict[str, str]:
    """Versions of the packages behind a result (a fresh copy: the lookup is done once per process)."""
    return dict(_package_versions())


@functools.cache
def _package_versions() -> tuple[tuple[str, str], ...]:
    # importlib.metadata scans the environment on every call (~20 ms): a job writing many datasets paid it each time
    out = {"python": sys.version.split()[0]}
    for name in PACKAGES:
        try:
            out[name] = version(name)
        except PackageNotFoundError:
            out[name] = "not installed"
    return tuple(out.items())


def config_sha256(config: Mapping[str, Any]) -> str:
    """SHA-256 of a configuration mapping in canonical JSON form."""
    text = json.dumps(config, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()


def check_cf(ds: xr.Dataset) -> None:
    """Raise ``ValueError`` naming every variable or coordinate without ``units``/``long_name``, or complex."""
    missing = []
    for name, var in list(ds.data_vars.items()) + list(ds.coords.items()):
        for attr in ("units", "long_name"):
            if attr not in var.attrs:
                missing.append(f"{name}: no {attr}")
        if np.iscomplexobj(var.values):
            missing.append(f"{name}: complex values (store real and imaginary parts)")
    if missing:
        raise ValueError("dataset is not CF-complete: " + "; ".join(missing))


def add_provenance(ds: xr.Dataset, *, config_hash: str, history: str) -> xr.Dataset:
    """Copy of ``ds`` with the global provenance attributes set."""
    return set_attributes(
        ds.copy(),
        {
            "calstudy_version": __version__,
            "config_sha256": config_hash,
            "history": history,
            "package_versions": dict(sorted(package_versions().items())),
            "Conventions": "CF-1.10",
        },
    )


def write_dataset(ds: xr.Dataset, path: str | os.PathLike[str], *, config_hash: str, history: str) -> Path:
    """Check, stamp with provenance and write ``ds`` to ``path`` (NetCDF4) atomically.

    A dataset that records its kind (``calstudy_dataset``) is also checked against the schema
    (:func:`calstudy.data.schema.check_dataset`: every variable declared, with its dims, units and
    long_name; every declared attribute decodable).
    """
    check_cf(ds)
    if KIND_ATTRIBUTE in ds.attrs:
        try:
            check_dataset(ds.drop_encoding(), undeclared_attributes=True)
        except DatasetFormatError as exc:
            raise DatasetFormatError(f"not written to {path}: {exc}") from None
    out = add_provenance(ds, config_hash=config_hash, history=history)
    for var in out.variables.values():
        # A string variable read from a file carries that file's fixed width in its encoding;
        # after a concat it would cut longer strings ("two-roller-stick" -> "two-roller-"):
        # strings are always written at the width of their values.
        if var.dtype.kind in "USO":
            var.encoding.pop("dtype", None)
            var.encoding.pop("char_dim_name", None)
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, format="NETCDF4", engine="netcdf4")
    return Path(path)


#: The HDF5 format signature (NetCDF4 files are HDF5 files); netCDF-C looks for it at offset 0 or 512·2^k.
HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"

#: What to do about a damaged dataset (every message of this module ends with it).
REMEDY = "delete it and run the workflow again: Snakemake rebuilds it (and what depends on it)"


class DamagedDatasetError(OSError):
    """A dataset file that cannot be read as NetCDF4: truncated, overwritten or not a dataset; the message names it."""


def _superblock_end_of_file(head: bytes, base: int) -> int | None:
    """The end-of-file address an HDF5 superblock (versions 0-3) at offset ``base`` of ``head`` records, or ``None``."""
    sb = head[base:]
    if len(sb) < 12:
        return None
    version = sb[8]
    if version in (0, 1):
        size_of_offsets = sb[13]
        addresses = 24 + (4 if version == 1 else 0)  # base, free-space info, end of file, driver info
        position = addresses + 2 * size_of_offsets
    elif version in (2, 3):
        size_of_offsets = sb[9]
        position = 12 + 2 * size_of_offsets  # base, superblock extension, end of file, root group
    else:
        return None
    if size_of_offsets not in (2, 4, 8, 16) or len(sb) < position + size_of_offsets:
        return None
    return base + int.from_bytes(sb[position : position + size_of_offsets], "little")


def damage(path: str | os.PathLike[str]) -> str | None:
    """Why ``path`` is not a complete NetCDF4 file, or ``None`` when its HDF5 header and size agree.

    Reads the first few hundred bytes only: the HDF5 signature and the superblock's end-of-file
    address, which a file cut short (a crash during a copy, a full disk) no longer reaches.
    Damage inside a file of the right size is found when it is read (:func:`read_dataset`).

    >>> import tempfile, pathlib
    >>> d = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (d / "x.nc").write_bytes(b"CDF")
    >>> damage(d / "x.nc")
    'not a NetCDF4 (HDF5) file: no HDF5 signature in its first 4 kB (3 bytes)'
    """
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(4096 + 128)
    for base in (0, 512, 1024, 2048, 4096):
        if head[base : base + 8] == HDF5_SIGNATURE:
            end = _superblock_end_of_file(head, base)
            if end is None:
                return f"unreadable HDF5 superblock ({size} bytes)"
            if size < end:
                return f"truncated: {size} bytes, its header records {end}"
            return None
    return f"not a NetCDF4 (HDF5) file: no HDF5 signature in its first 4 kB ({size} bytes)"


def damaged_datasets(paths: Iterable[str | os.PathLike[str]]) -> list[str]:
    """One line ``"<path>: <why>"`` per existing ``*.nc`` file among ``paths`` (directories searched) that is damaged."""
    found = []
    for path in map(Path, paths):
        files = sorted(path.rglob("*.nc")) if path.is_dir() else [path] if path.suffix == ".nc" and path.exists() else []
        for file in files:
            why = damage(file)
            if why is not None:
                found.append(f"{file}: {why}")
    return found


def _checked(path: str | os.PathLike[str]) -> None:
    if not Path(path).is_file():
        raise FileNotFoundError(f"no dataset at {path}")
    why = damage(path)
    if why is not None:
        raise DamagedDatasetError(f"damaged dataset {path}: {why}; {REMEDY}")


#: Errors of netCDF4/HDF5 about the inside of a file.
_READ_ERRORS = (OSError, RuntimeError, ValueError, KeyError)


def read_dataset(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read a dataset fully into memory (the file is closed on return).

    The path stays in ``ds.encoding["source"]``: errors of the accessor (``ds.calstudy``) name the file.

    Raises
    ------
    FileNotFoundError
        No file at ``path``.
    DamagedDatasetError
        The file is truncated or not a NetCDF4 dataset (the message names it and what to do).
    """
    _checked(path)
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            out = ds.load()
    except _READ_ERRORS as exc:  # netCDF4/HDF5 errors inside the file
        raise DamagedDatasetError(f"damaged dataset {path}: cannot be read as NetCDF4 ({exc}); {REMEDY}") from exc
    out.encoding["source"] = str(path)
    return out


@contextlib.contextmanager
def open_dataset(path: str | os.PathLike[str]) -> Iterator[xr.Dataset]:
    """The dataset at ``path`` opened lazily: a variable is read from the file when its values are used.

    For large datasets of which a step needs a part (the rows of a grid that one chunk
    computes, the variables a figure draws); the file is closed when the ``with`` block ends
    (load what must outlive it with ``.load()`` or ``.values``). Same checks and errors as
    :func:`read_dataset`; ``ds.encoding["source"]`` is the path.

    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "x.nc"
    >>> _ = write_dataset(xr.Dataset({"a": ("i", np.arange(3.0), {"units": "1", "long_name": "a"})},
    ...                  coords={"i": ("i", np.arange(3), {"units": "1", "long_name": "i"})}), path, config_hash="", history="")
    >>> with open_dataset(path) as ds:
    ...     float(ds["a"][2])
    2.0
    """
    _checked(path)
    try:
        ds = xr.open_dataset(path, engine="netcdf4")
    except _READ_ERRORS as exc:
        raise DamagedDatasetError(f"damaged dataset {path}: cannot be read as NetCDF4 ({exc}); {REMEDY}") from exc
    ds.encoding["source"] = str(path)
    try:
        yield ds
    finally:
        ds.close()
