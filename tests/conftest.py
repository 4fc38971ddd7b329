"""Shared test fixtures: paths to the public IFC models in ../shared/data/ifc."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED_IFC = ROOT.parent / "shared" / "data" / "ifc"
IFC_MODELS = {
    "fzk": SHARED_IFC / "AC20-FZK-Haus.ifc",
    "duplex": SHARED_IFC / "duplex.ifc",
    "samplehouse": SHARED_IFC / "SampleHouse4.ifc",
    "3rooms": SHARED_IFC / "3rooms_Heater_AirTerminal_Table_with_SB.ifc",
}


@pytest.fixture(scope="session", autouse=True)
def isolated_cache(tmp_path_factory):
    """One geometry / answer cache for the whole test session, never the user's cache folder."""
    mp = pytest.MonkeyPatch()
    mp.setenv("BIMNAV_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "bimnav-cache"))
    yield
    mp.undo()


@pytest.fixture(scope="session")
def scenes(shared_ifc):
    """``scenes(key)``: the shared model ``key`` loaded once per session (no progress output)."""
    from bimnav.io.ifc import load_ifc

    loaded = {}

    def get(key):
        if key not in loaded:
            loaded[key] = load_ifc(shared_ifc[key], progress=False)
        return loaded[key]

    return get


def require_shared(paths) -> None:
    """Skip (outside CI) or fail (with ``CI`` set) when files of ``../shared`` are missing."""
    missing = [str(p) for p in paths if not Path(p).exists()]
    if not missing:
        return
    message = f"shared files missing (expected in ../shared beside the repo): {', '.join(missing)}"
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


@pytest.fixture(scope="session")
def shared_ifc() -> dict[str, Path]:
    """Paths of the public IFC models in ../shared/data/ifc (skip without them, fail in CI)."""
    require_shared(IFC_MODELS.values())
    return dict(IFC_MODELS)
