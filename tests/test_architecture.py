"""The layers the README draws are the layers the code keeps.

The import contract lives in pyproject.toml (``[tool.importlinter]``); this test runs it with
import-linter and checks that the README's layer diagram lists the same layers in the same order.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def contract_layers() -> list[str]:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    (contract,) = [c for c in config["tool"]["importlinter"]["contracts"] if c["type"] == "layers"]
    return [" | ".join(part.strip() for part in layer.split("|")) for layer in contract["layers"]]


def readme_layers() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"<!-- layers: begin -->\s*```text\n(.*?)```\s*<!-- layers: end -->", text, re.S)
    assert block, "README.md has no layer diagram between <!-- layers: begin --> and <!-- layers: end -->"
    layers = []
    for line in block.group(1).splitlines():
        names = line.split("#")[0].strip()
        if names and not set(names) <= set("│▼↓ "):
            layers.append(" | ".join(n.strip() for n in names.split("|")))
    return layers


def test_imports_only_point_down():
    lint = Path(sys.executable).with_name("lint-imports")
    done = subprocess.run([str(lint) if lint.exists() else "lint-imports", "--no-cache"], cwd=ROOT,
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-2000:]
    assert "BROKEN" not in done.stdout and "KEPT" in done.stdout


def test_the_readme_draws_the_contract():
    assert readme_layers() == contract_layers()


def test_every_package_is_in_a_layer():
    listed = {n.strip() for layer in contract_layers() for n in layer.split("|")}
    src = ROOT / "src" / "bimnav"
    present = {p.name for p in src.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    present |= {p.stem for p in src.glob("*.py") if p.stem != "__init__"}
    assert present <= listed, f"not in any layer of the import contract: {sorted(present - listed)}"
