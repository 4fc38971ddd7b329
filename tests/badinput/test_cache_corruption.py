"""Every kind of cache file, truncated, bit-flipped or replaced: the next run warns once and succeeds.

Geometry (``ifc/``) and footprint (``footprints/``) entries are checked end to end through a
real floor plan of a real IFC file; numba's ``.nbi`` / ``.nbc`` files through
:func:`bimnav._jit.check_numba_cache` and once through a real ``bimnav plan`` in a fresh
process; the LLM answer cache (``assess/``, owned by the LLM client) must never crash a run.
"""

from __future__ import annotations

import io
import os
import pickle
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import bimnav
from bimnav._cache import CacheWarning, pack_entry, unpack_entry
from bimnav._jit import NumbaCacheWarning, check_numba_cache
from bimnav.examples import example_path


def truncate(p: Path) -> None:
    data = p.read_bytes()
    p.write_bytes(data[: len(data) // 2])


def bitflip(p: Path) -> None:
    with open(p, "r+b") as fh:
        fh.seek(os.path.getsize(p) * 2 // 3)
        byte = fh.read(1)
        fh.seek(-1, os.SEEK_CUR)
        fh.write(bytes([byte[0] ^ 0x10]))


def replace_random(p: Path) -> None:
    p.write_bytes(np.random.default_rng(1).bytes(os.path.getsize(p)))


def replace_plain_npz(p: Path) -> None:
    """An ordinary (unchecked) npz in place of the entry: the format of bimnav 0.1's caches."""
    buf = io.BytesIO()
    np.savez(buf, ids=np.array([1]), n_verts=np.array([3]), n_faces=np.array([1]),
             verts=np.zeros((3, 3)), faces=np.array([[0, 1, 2]], dtype=np.int32))
    p.write_bytes(buf.getvalue())


def out_of_range(p: Path) -> None:
    """A well-formed entry with a valid checksum whose indices point past the arrays."""
    from bimnav.geometry import footprint_cache
    from bimnav.io import ifc_cache

    assert ifc_cache.FORMAT_VERSION == footprint_cache.FORMAT_VERSION
    version = ifc_cache.FORMAT_VERSION
    with np.load(io.BytesIO(unpack_entry(p.read_bytes(), version))) as data:
        arrays = {k: data[k] for k in data.files}
    if "faces" in arrays:  # geometry: face indices past the vertices
        arrays["faces"] = arrays["faces"] + 10**6
    else:  # footprints: offsets past the buffer
        arrays["ends"] = arrays["ends"] + 10**6
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    p.write_bytes(pack_entry(buf.getvalue(), version))


CORRUPTIONS = {"truncated": truncate, "bit-flipped": bitflip, "replaced-random": replace_random,
               "replaced-plain-npz": replace_plain_npz, "out-of-range-indices": out_of_range}


def floor_walkable(model: Path, cache: bool = True) -> tuple[np.ndarray, list]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        scene = bimnav.load(model, progress=False, cache=cache)
        grid = bimnav.floorplan(scene, resolution=0.1, cache=cache)
    return grid.walkable, [w for w in caught if issubclass(w.category, CacheWarning)]


@pytest.fixture(scope="module")
def model(tmp_path_factory) -> Path:
    # a bundled model with furniture meshes, so both the geometry and the footprint caches fill
    # (and the test needs no ../shared)
    return Path(bimnav.__file__).parent / "examples" / "suite_scenario1.ifc"


@pytest.mark.parametrize("kind", ["ifc", "footprints"])
@pytest.mark.parametrize("how", list(CORRUPTIONS))
def test_bad_entry_warns_once_is_deleted_and_rebuilt(kind, how, model, tmp_path, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "cache"))
    clean, warned = floor_walkable(model)
    assert warned == []
    entries = sorted((tmp_path / "cache" / kind).glob("*.npz"))
    assert entries, f"no {kind} cache entry was written"
    CORRUPTIONS[how](entries[0])
    again, warned = floor_walkable(model)
    assert len(warned) == 1, [str(w.message) for w in warned]
    assert "bad cache entry" in str(warned[0].message)
    assert (again == clean).all()
    third, warned = floor_walkable(model)  # rebuilt: read back without a word
    assert warned == [] and (third == clean).all()


@pytest.mark.parametrize("kind", ["ifc", "footprints"])
def test_no_cache_replaces_a_bad_entry_without_reading_it(kind, model, tmp_path, monkeypatch):
    monkeypatch.setenv("BIMNAV_CACHE_DIR", str(tmp_path / "cache"))
    clean, _ = floor_walkable(model)
    entry = min((tmp_path / "cache" / kind).glob("*.npz"))
    truncate(entry)
    fresh, warned = floor_walkable(model, cache=False)
    assert warned == [] and (fresh == clean).all()  # never read ...
    assert unpack_entry(entry.read_bytes(), 2) is not None  # ... but replaced
    _, warned = floor_walkable(model)
    assert warned == []


# --- numba ------------------------------------------------------------------------------------


def fake_numba_cache(folder: Path) -> dict[str, Path]:
    """Index and data files shaped like numba's (an .nbi holds two pickles, an .nbc one)."""
    folder.mkdir(parents=True, exist_ok=True)
    nbi = folder / "_astar_kernel.astar_run-19.py311.nbi"
    nbc = folder / "_astar_kernel.astar_run-19.py311.1.nbc"
    other = folder / "_grid8.walk_back-62.py311.nbi"
    nbi.write_bytes(pickle.dumps("0.60.0") + pickle.dumps((1.0, {"sig": "_astar_kernel.astar_run-19.py311.1.nbc"})))
    nbc.write_bytes(pickle.dumps({"code": bytes(range(256)) * 40}))
    other.write_bytes(pickle.dumps("0.60.0") + pickle.dumps((1.0, {})))
    return {"nbi": nbi, "nbc": nbc, "other": other}


@pytest.mark.parametrize("file", ["nbi", "nbc"])
@pytest.mark.parametrize("how", ["truncated", "bit-flipped", "replaced-random"])
def test_bad_numba_file_warns_once_and_goes_with_its_kernel(file, how, tmp_path):
    files = fake_numba_cache(tmp_path / "numba" / "search_x")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert check_numba_cache(str(tmp_path / "numba")) == []  # all good: noted
        CORRUPTIONS[how](files[file])
        removed = check_numba_cache(str(tmp_path / "numba"))
        assert check_numba_cache(str(tmp_path / "numba")) == []  # once
    warned = [w for w in caught if issubclass(w.category, NumbaCacheWarning)]
    assert len(warned) == 1
    assert sorted(removed) == sorted([files["nbi"].name, files["nbc"].name])
    assert not files["nbi"].exists() and not files["nbc"].exists() and files["other"].exists()


@pytest.mark.slow
@pytest.mark.parametrize("how", ["truncated-nbi", "bit-flipped-nbc"])
def test_real_numba_cache_damage_warns_once_and_plans(how, tmp_path):
    """A fresh process over a copy of the real kernel cache with one kernel's file damaged."""
    import bimnav._jit as jit

    source = Path(os.environ.get("NUMBA_CACHE_DIR") or jit.CACHE_DIR or "")
    kernels = sorted(source.rglob("_astar_kernel.astar_run-*.nbi")) if source.is_dir() else []
    if not kernels:
        pytest.skip("no compiled numba cache to copy (run any plan first)")
    cache = tmp_path / "numba"
    shutil.copytree(kernels[0].parent, cache / kernels[0].parent.name)
    assert check_numba_cache(str(cache)) == []  # the copy is good, and noted as such
    nbi = min(cache.rglob("_astar_kernel.astar_run-*.nbi"))
    if how == "truncated-nbi":
        truncate(nbi)
    else:
        bitflip(min(cache.rglob("_astar_kernel.astar_run-*.nbc")))
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache), "BIMNAV_CACHE_DIR": str(tmp_path / "c")}
    args = [sys.executable, "-m", "bimnav.cli", "plan", str(example_path("corridor.json")),
            "--start=0.8,1.25", "--goal=8.75,8.3", "--planner", "astar", "--quiet", "--no-figures",
            "--out", str(tmp_path / "out")]
    first = subprocess.run(args, env=env, capture_output=True, text=True, timeout=300, check=False)
    assert first.returncode == 0, first.stderr
    warned = [line for line in first.stderr.splitlines() if line.startswith("bimnav: warning:")]
    assert len(warned) == 1 and "numba cache" in warned[0], first.stderr
    assert "Traceback" not in first.stderr
    second = subprocess.run(args, env=env, capture_output=True, text=True, timeout=300, check=False)
    assert second.returncode == 0 and "warning" not in second.stderr, second.stderr


# --- the LLM answer cache: cached answers are validated like fresh ones -------------------------


@pytest.mark.parametrize("how", ["truncated", "bit-flipped", "replaced-random",
                                 "danger-5", "danger-nan", "danger-negative", "not-an-object"])
def test_bad_answer_entry_never_crashes(how, tmp_path):
    from bimnav.semantics.base import Rating
    from bimnav.semantics.cache import AnswerCache

    cache = AnswerCache(tmp_path / "assess")
    key = "ab" + "0" * 62
    assert cache.put(key, Rating(danger=0.4, reason="sharp edges"))
    path = next((tmp_path / "assess").rglob("*.json"))
    edits = {"danger-5": '{"danger": 5.0, "reason": "x"}', "danger-nan": '{"danger": NaN, "reason": "x"}',
             "danger-negative": '{"danger": -1, "reason": "x"}', "not-an-object": '"just text"'}
    if how in edits:
        path.write_text(edits[how])
    else:
        CORRUPTIONS[how](path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            got = cache.get(key)
        except bimnav.BimnavError:
            got = None  # a clear error is acceptable; a pydantic/JSON traceback is not
    assert got is None or 0.0 <= got.danger <= 1.0
    assert len(caught) <= 1
    assert cache.put(key, Rating(danger=0.4, reason="sharp edges"))
    assert cache.get(key).danger == pytest.approx(0.4)
