"""Tidy tables and the package's one atomic writer: whole files, umask-respecting modes."""
import os
import stat

import pandas as pd
import pytest

from gearstudy.tables import atomic_write, write_table, write_text


@pytest.fixture
def umask():
    """os.umask, with the process's umask restored afterwards."""
    old = os.umask(0o022)
    os.umask(old)
    yield os.umask
    os.umask(old)


@pytest.mark.parametrize("mask, mode", [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_written_files_follow_the_umask(tmp_path, umask, mask, mode):
    umask(mask)
    df = pd.DataFrame({"a": [1.0, 2.0], "b": ["x", "y"]})
    paths = [tmp_path / "t.parquet", tmp_path / "t.csv", tmp_path / "t.txt", tmp_path / "sub" / "t.bin"]
    write_table(df, paths[0])
    write_table(df, paths[1])
    write_text("hello\n", paths[2])
    atomic_write(paths[3], b"\x00\x01")
    assert [stat.S_IMODE(p.stat().st_mode) for p in paths] == [mode] * 4
    assert pd.read_parquet(paths[0]).equals(df) and paths[3].read_bytes() == b"\x00\x01"


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "t.txt"
    write_text("old\n", path)

    def fail(tmp):
        tmp.write_text("half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        atomic_write(path, fail)
    assert path.read_text() == "old\n" and sorted(p.name for p in tmp_path.iterdir()) == ["t.txt"]
