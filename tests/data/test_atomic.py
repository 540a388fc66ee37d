"""Atomic writes: the data reach the disk before the rename, the directory entry after it (issue 11)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from calstudy.data import atomic
from calstudy.data.atomic import atomic_path, atomic_write


def _record(monkeypatch: pytest.MonkeyPatch) -> list[tuple[str, str]]:
    """Wrap ``os.fsync`` and ``os.replace`` in calstudy.data.atomic: log (call, what) in call order."""
    calls: list[tuple[str, str]] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        calls.append(("fsync", os.readlink(f"/proc/self/fd/{fd}") if Path("/proc/self/fd").exists() else str(fd)))
        real_fsync(fd)

    def replace(src, dst) -> None:
        calls.append(("replace", str(dst)))
        real_replace(src, dst)

    monkeypatch.setattr(atomic.os, "fsync", fsync)
    monkeypatch.setattr(atomic.os, "replace", replace)
    return calls


@pytest.mark.skipif(not Path("/proc/self/fd").exists(), reason="names the fsynced descriptors through /proc")
def test_file_fsynced_before_rename_and_directory_after(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    calls = _record(monkeypatch)
    target = tmp_path / "out" / "result.txt"
    atomic_write(target, "complete")
    assert target.read_text() == "complete"
    kinds = [kind for kind, _ in calls]
    assert kinds == ["fsync", "replace", "fsync"], calls
    (_, synced_file), (_, renamed_to), (_, synced_dir) = calls
    assert Path(synced_file).parent == target.parent and Path(synced_file).name.startswith(".result.txt.")
    assert renamed_to == str(target)
    assert Path(synced_dir) == target.parent


def test_fsynced_file_holds_the_written_data(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """At the file's fsync the temporary file already holds every byte (written and closed by the caller)."""
    sizes: list[int] = []
    real_fsync = os.fsync

    def fsync(fd: int) -> None:
        sizes.append(os.fstat(fd).st_size)
        real_fsync(fd)

    monkeypatch.setattr(atomic.os, "fsync", fsync)
    data = b"x" * 100_000
    atomic_write(tmp_path / "big.bin", data)
    assert sizes[0] == len(data)


def test_failure_leaves_the_old_file_and_no_temporary(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    target = tmp_path / "result.txt"
    target.write_text("old")

    def broken_fsync(fd: int) -> None:
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(atomic.os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="Input/output"):
        atomic_write(target, "new")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["result.txt"]


def test_exception_inside_the_block_renames_nothing(tmp_path: Path) -> None:
    target = tmp_path / "result.nc"
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("writer failed")
    assert list(tmp_path.iterdir()) == []
