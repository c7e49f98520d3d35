"""Atomic writes: all or nothing, and files get the mode a plain open() would give."""

import os
import stat

import pytest

from treevo.atomic import atomic_write_bytes, atomic_write_text


@pytest.fixture
def umask():
    old = os.umask(0o022)
    yield lambda mask: os.umask(mask)
    os.umask(old)


@pytest.mark.parametrize(("mask", "mode"), [(0o022, 0o644), (0o002, 0o664), (0o077, 0o600), (0o000, 0o666)])
def test_files_get_0666_less_the_umask_not_mkstemps_0600(tmp_path, umask, mask, mode):
    umask(mask)
    path = tmp_path / "out.json"
    atomic_write_text(path, "{}\n")
    assert stat.S_IMODE(path.stat().st_mode) == mode
    assert path.read_text() == "{}\n"
    with open(tmp_path / "plain", "w"):  # what the mode is compared with
        pass
    assert stat.S_IMODE((tmp_path / "plain").stat().st_mode) == mode


def test_replacing_leaves_no_temporary_file(tmp_path):
    path = tmp_path / "sub" / "data.bin"
    atomic_write_bytes(path, b"one")
    atomic_write_bytes(path, b"two")
    assert path.read_bytes() == b"two"
    assert [p.name for p in path.parent.iterdir()] == ["data.bin"]
