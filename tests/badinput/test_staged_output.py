"""Staged outputs: a run's files arrive together or not at all, and the next run cleans up after a killed one."""

from __future__ import annotations

import os
import resource
import subprocess
import sys
import warnings
from pathlib import Path

import pytest
from badinput_corpus import snapshot

from bimnav._files import MANIFEST, read_manifest, staged_output, write_text
from bimnav.cli import main
from bimnav.errors import OutputError
from bimnav.examples import example_path

MODEL = str(example_path("corridor.json"))
PLAN = ["plan", MODEL, "--start=0.8,1.25", "--goal=8.75,8.3", "--reproducible", "--quiet"]


def plan(out: Path, *extra: str) -> int:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return main([*PLAN, "--out", str(out), *extra])


def test_a_set_replaces_the_previous_one_and_keeps_the_users_files(tmp_path, capsys):
    out = tmp_path / "out"
    assert plan(out) == 0
    (out / "my-notes.txt").write_text("mine")
    assert "plan.png" in read_manifest(out)
    assert plan(out, "--no-figures") == 0
    names = {p.name for p in out.iterdir()}
    assert "plan.png" not in names, "a file of the previous set must not stay with the new one"
    assert {"report.json", "path.json", "explanation.md", "my-notes.txt", MANIFEST} <= names
    assert (out / "my-notes.txt").read_text() == "mine"
    assert set(read_manifest(out)) == {"report.json", "path.json", "explanation.md"}


def test_file_by_file_when_the_folder_holds_the_users_folders(tmp_path):
    out = tmp_path / "out"
    (out / "photos").mkdir(parents=True)
    (out / "photos" / "a.jpg").write_bytes(b"jpg")
    assert plan(out) == 0
    assert plan(out, "--no-figures") == 0
    assert (out / "photos" / "a.jpg").read_bytes() == b"jpg"
    assert not (out / "plan.png").exists() and (out / "report.json").is_file()


def test_a_symlinked_out_stays_a_symlink(tmp_path):
    real = tmp_path / "real"
    real.mkdir()
    link = tmp_path / "link"
    link.symlink_to(real)
    assert plan(link) == 0
    assert plan(link, "--no-figures") == 0
    assert link.is_symlink() and (real / "report.json").is_file() and not (real / "plan.png").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


def test_the_next_run_cleans_stale_staging_and_part_files(tmp_path):
    out = tmp_path / "out"
    dead = tmp_path / f".out.bimnav-staging.{2**22 + 7}.abc"  # no such process
    dead.mkdir()
    (dead / "report.json").write_text("{}")
    alive = tmp_path / f".out.bimnav-staging.{os.getppid()}.xyz"  # a running process: a concurrent run
    alive.mkdir()
    out.mkdir()
    (out / ".report.json.k3j2.part").write_text("half")
    assert plan(out) == 0
    assert not dead.exists() and alive.exists()
    assert not list(out.glob("*.part"))


def test_a_failing_block_leaves_nothing(tmp_path):
    out = tmp_path / "out"
    with pytest.raises(RuntimeError), staged_output(out) as stage:
        write_text(stage / "explanation.md", "half of it")
        raise RuntimeError("plan.png could not be drawn")
    assert not out.exists()
    assert [p.name for p in tmp_path.iterdir()] == []


def test_a_folder_in_the_way_is_one_line_and_changes_nothing(tmp_path):
    out = tmp_path / "out"
    assert plan(out) == 0
    (out / "path.json").unlink()
    (out / "path.json").mkdir()
    before = snapshot(out)
    with pytest.raises(OutputError, match="path.json"), staged_output(out) as stage:
        write_text(stage / "path.json", "{}")
        write_text(stage / "report.json", "{}")
    assert snapshot(out) == before


def _limit_file_size() -> None:
    resource.setrlimit(resource.RLIMIT_FSIZE, (40_000, 40_000))  # plan.png is ~100 kB


@pytest.mark.slow
def test_a_full_disk_leaves_the_previous_set(tmp_path):
    """``ulimit -f``: plan.png cannot be written; one line, exit 2, the previous set untouched."""
    out = tmp_path / "out"
    assert plan(out, "--no-figures") == 0
    before = snapshot(out)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    done = subprocess.run([sys.executable, "-m", "bimnav.cli", *PLAN, "--out", str(out)], env=env,
                          capture_output=True, text=True, timeout=300, preexec_fn=_limit_file_size, check=False)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("bimnav: error: cannot write") and "plan.png" in lines[0], lines
    assert snapshot(out) == before
    assert not [p for p in tmp_path.iterdir() if "staging" in p.name]


@pytest.mark.slow
def test_evaluate_and_floorplan_are_staged(tmp_path, capsys):
    out = tmp_path / "ev"
    (out / "evaluation.json").mkdir(parents=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(["evaluate", MODEL, "--missions", "2", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "evaluation.json" in err[0]
    assert [p.name for p in out.iterdir()] == ["evaluation.json"]
    fp = tmp_path / "fp"
    assert main(["floorplan", MODEL, "--out", str(fp), "--quiet"]) == 0
    assert set(read_manifest(fp)) == {"floorplan.png", "floorplan.npz", "objects.json"}
