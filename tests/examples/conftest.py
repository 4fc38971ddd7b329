"""Fixtures for the suite tests: the shipped files, opened and triangulated once per session."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import ifcopenshell
import pytest
import trimesh
from suite_plan import world_meshes

from bimnav.examples import example_path, load_missions


@dataclass
class SuiteModel:
    name: str
    path: Path
    model: ifcopenshell.file
    meshes: dict[int, trimesh.Trimesh]
    log_errors: list[str]
    mission: dict

    def mesh(self, entity: ifcopenshell.entity_instance) -> trimesh.Trimesh:
        return self.meshes[entity.id()]

    def by_name(self, ifc_class: str, name: str) -> ifcopenshell.entity_instance:
        found = [e for e in self.model.by_type(ifc_class) if e.Name == name]
        assert len(found) == 1, f"expected one {ifc_class} named {name!r}, found {len(found)}"
        return found[0]


@pytest.fixture(scope="session")
def suite() -> dict[str, SuiteModel]:
    out = {}
    for name, mission in load_missions().items():
        path = example_path(mission["ifc"])
        model, meshes, errors = world_meshes(path)
        out[name] = SuiteModel(name, path, model, meshes, errors, mission)
    return out


@pytest.fixture(params=["scenario1", "scenario2"])
def scenario(request, suite) -> SuiteModel:
    return suite[request.param]
