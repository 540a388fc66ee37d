"""NetCDF writing and reading: strings survive a round trip whatever encoding they inherited; damaged files are named."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from calstudy.data.netcdf import (
    HDF5_SIGNATURE,
    DamagedDatasetError,
    damage,
    damaged_datasets,
    open_dataset,
    read_dataset,
    write_dataset,
)


def _table(names: list[str]) -> xr.Dataset:
    return xr.Dataset(
        {"model": ("row", names, {"long_name": "model", "units": "1"})},
        coords={"row": ("row", list(range(len(names))), {"long_name": "table row", "units": "1"})},
    )


def test_strings_read_from_a_narrow_file_are_not_cut_when_joined_and_written(tmp_path):
    short, long = tmp_path / "a.nc", tmp_path / "b.nc"
    write_dataset(_table(["single-slip"]), short, config_hash="x", history="h")
    write_dataset(_table(["two-roller-stick"]), long, config_hash="x", history="h")
    joined = xr.concat([read_dataset(short), read_dataset(long)], dim="row")
    assert joined["model"].encoding.get("dtype") is not None  # the narrow width is inherited...
    out = tmp_path / "joined.nc"
    write_dataset(joined, out, config_hash="x", history="h")
    assert list(read_dataset(out)["model"].values) == ["single-slip", "two-roller-stick"]  # ...and not applied


def test_read_dataset_names_a_damaged_file(tmp_path):
    """Truncated, metadata zeroed, not a dataset at all: each refused with the file's name (zeroed *data* go unnoticed)."""
    good = write_dataset(
        xr.Dataset({"a": ("x", np.arange(1000.0), {"units": "1", "long_name": "a"})}),
        tmp_path / "good.nc",
        config_hash="0",
        history="test",
    )
    data = good.read_bytes()
    cases = {
        "truncated.nc": data[: len(data) // 2],
        "zeroed.nc": data[:100] + bytes(1900) + data[2000:],  # the metadata after the superblock
        "text.nc": b"not a dataset\n",
    }
    for name, content in cases.items():
        (tmp_path / name).write_bytes(content)
        with pytest.raises(DamagedDatasetError, match=f"damaged dataset {tmp_path / name}"):
            read_dataset(tmp_path / name)
    assert read_dataset(good)["a"].values.sum() == pytest.approx(999 * 500)
    found = damaged_datasets([tmp_path])
    assert [line.split(":")[0] for line in found] == [str(tmp_path / "text.nc"), str(tmp_path / "truncated.nc")]


@pytest.mark.parametrize("version", [0, 1, 2, 3])
def test_damage_reads_the_end_of_file_address_of_every_superblock_version(tmp_path, version):
    """A synthetic superblock (layout of the HDF5 file format specification) recording 4096 bytes: short, exact, longer."""
    offsets = 8
    if version in (0, 1):
        head = HDF5_SIGNATURE + bytes([version, 0, 0, 0, 0, offsets, 8, 0]) + bytes(8 + (4 if version == 1 else 0))
    else:
        head = HDF5_SIGNATURE + bytes([version, offsets, 8, 0])
    head += (0).to_bytes(8, "little") + (2**64 - 1).to_bytes(8, "little") + (4096).to_bytes(8, "little") + bytes(16)
    for size, expected in ((4095, "truncated: 4095 bytes, its header records 4096"), (4096, None), (5000, None)):
        path = tmp_path / f"v{version}_{size}.nc"
        path.write_bytes(head + bytes(size - len(head)))
        assert damage(path) == expected


def test_open_dataset_reads_lazily_what_is_used_and_refuses_what_read_dataset_refuses(tmp_path):
    path = write_dataset(
        xr.Dataset({"a": (("x", "y"), np.arange(20.0).reshape(4, 5), {"units": "1", "long_name": "a"})}),
        tmp_path / "a.nc",
        config_hash="0",
        history="test",
    )
    with open_dataset(path) as ds:
        assert not ds["a"].variable._in_memory  # nothing read yet
        np.testing.assert_array_equal(ds["a"].isel(x=slice(1, 3)).values, read_dataset(path)["a"].values[1:3])
        assert ds.encoding["source"] == str(path)
        rows = ds["a"].isel(x=0).load()
    np.testing.assert_array_equal(rows.values, np.arange(5.0))  # what was loaded outlives the file
    (tmp_path / "cut.nc").write_bytes(path.read_bytes()[:100])
    with pytest.raises(DamagedDatasetError, match=r"damaged dataset .*cut\.nc"), open_dataset(tmp_path / "cut.nc"):
        pass
    with pytest.raises(FileNotFoundError), open_dataset(tmp_path / "none.nc"):
        pass
