"""bimnav._jit: numba's compile cache goes to the user cache dir, safely, unless the user chose one."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

PROBE = (
    "import os, numpy as np, bimnav._jit as j\n"
    "from bimnav.search import astar\n"
    "r = astar(np.ones((8, 8), bool), (0, 0), (7, 7))\n"
    "print(os.environ['NUMBA_CACHE_DIR']); print(round(r.length, 6))\n"
)


def _env(tmp_path: Path, **extra: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    env["XDG_CACHE_HOME"] = str(tmp_path / "xdg")  # platformdirs' user cache root on Linux
    env.update(extra)
    return env


@pytest.mark.slow
def test_two_processes_at_once_share_a_fresh_user_cache(tmp_path):
    """Both compile into the same empty cache concurrently and both get the right answer."""
    env = _env(tmp_path)
    procs = [subprocess.Popen([sys.executable, "-c", PROBE], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True) for _ in range(2)]  # fmt: skip
    outputs = [p.communicate(timeout=300) for p in procs]
    expected_dir = tmp_path / "xdg" / "bimnav" / "numba"
    for proc, (out, err) in zip(procs, outputs):
        assert proc.returncode == 0, err
        cache_dir, length = out.split()
        assert Path(cache_dir) == expected_dir
        assert float(length) == pytest.approx(7 * 2**0.5, abs=1e-6)
    cached = list(expected_dir.rglob("*.nbi"))
    assert any("_astar_kernel" in p.name for p in cached), cached
    # a third process finds the kernels cached and still agrees
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout.split()[1]) == pytest.approx(7 * 2**0.5, abs=1e-6)


def test_user_setting_is_respected(tmp_path):
    mine = tmp_path / "my-numba-cache"
    code = "import os, bimnav._jit as j; print(os.environ['NUMBA_CACHE_DIR']); print(j.CACHE_DIR)"
    out = subprocess.run([sys.executable, "-c", code], env=_env(tmp_path, NUMBA_CACHE_DIR=str(mine)),
                         capture_output=True, text=True, timeout=120)  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == [str(mine), str(mine)]
    assert not (tmp_path / "xdg" / "bimnav").exists()


def test_late_import_still_reaches_numba(tmp_path):
    """If numba was imported first, numba's config is reloaded so the directory still takes effect."""
    code = ("import numba\nfrom numba.core import config\nimport bimnav._jit as j\n"
            "print(config.CACHE_DIR)")  # fmt: skip
    out = subprocess.run([sys.executable, "-c", code], env=_env(tmp_path), capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert Path(out.stdout.strip()) == tmp_path / "xdg" / "bimnav" / "numba"
