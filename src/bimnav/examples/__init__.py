"""Example models shipped with bimnav.

The paper's suite of rooms, re-created as IFC4 (``suite_scenario1.ifc``, ``suite_scenario2.ifc``)
with its two missions (``missions.json``); rebuild them with
``python -m bimnav.examples.build_suite``. See ``docs/suite.md``.

Two small multi-storey models for routes across storeys: ``office_lifts_ramp.ifc`` (two lifts
and a ramp) and ``hospital_wing.ifc`` (two bed lifts); rebuild them with
``python -m bimnav.examples.build_multistorey``. See ``docs/multistorey.md``.

>>> example_path("suite_scenario1.ifc").name
'suite_scenario1.ifc'
>>> load_missions()["scenario2"]["doors"]["side"]["name"]
'Door A-side'
"""

from __future__ import annotations

import json
from importlib import resources
from pathlib import Path
from typing import Any

from ..errors import InputError

SUITE_FILES = ("suite_scenario1.ifc", "suite_scenario2.ifc", "missions.json")


def available_examples() -> list[str]:
    """Names of the data files shipped in this package (IFC, JSON), sorted."""
    folder = resources.files(__name__)
    return sorted(
        entry.name for entry in folder.iterdir() if entry.is_file() and entry.name.endswith((".ifc", ".json"))
    )


def example_path(name: str) -> Path:
    """The path of the shipped example file ``name`` (e.g. ``"suite_scenario1.ifc"``).

    Raises
    ------
    InputError
        If no example of that name is shipped.
    """
    entry = resources.files(__name__) / name
    if not entry.is_file():
        raise InputError(
            f"there is no example file named {name!r}",
            hint="available: " + ", ".join(available_examples()),
        )
    return Path(str(entry))


def load_missions() -> dict[str, Any]:
    """The suite's missions, by scenario name (``"scenario1"``, ``"scenario2"``).

    Each mission has ``ifc`` (a file name for :func:`example_path`), ``storey``, ``start`` and
    ``goal`` (``[x, y]`` in metres), ``robot_radius``, a site ``context`` sentence, the ``doors``
    (name and GlobalId of Lab 101's main and side doors and of Door B), the three ``objects``
    and the numbers the paper reports (``paper_results``). The paper's own danger levels per
    family are under ``load_missions_document()["paper_danger_levels"]``.
    """
    return load_missions_document()["scenarios"]


def load_missions_document() -> dict[str, Any]:
    """The whole ``missions.json``: suite metadata, the paper's danger levels and the scenarios."""
    path = example_path("missions.json")
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise InputError(f"the shipped missions file {path} is not valid JSON: {exc}") from exc
