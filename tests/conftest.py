"""Shared test fixtures: paths to the public IFC models in ../shared/data/ifc."""

from __future__ import annotations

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


@pytest.fixture(scope="session")
def shared_ifc() -> dict[str, Path]:
    missing = [str(p) for p in IFC_MODELS.values() if not p.exists()]
    if missing:
        pytest.fail(f"shared IFC models missing (expected beside the repo): {missing}")
    return dict(IFC_MODELS)
