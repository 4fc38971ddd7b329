"""Kill ``bimnav plan`` (SIGKILL and SIGTERM) at random points and check what it leaves in ``--out``.

Each trial forks a real process from this (warmed-up) one, so a run takes well under a second
and 50 trials fit in the time budget; the kill is a real signal to a real process. After each
kill ``--out`` must hold exactly what it held before (nothing new, or the previous complete set)
or the new complete set, and no staging folder may stay once the next run is done; that next
run must succeed and write the reference set byte for byte (``--reproducible``).
"""

from __future__ import annotations

import os
import random
import shutil
import signal
import sys
import time
from collections import Counter
from pathlib import Path

import pytest
from badinput_corpus import snapshot

from bimnav.examples import example_path

pytestmark = pytest.mark.slow

TRIALS = 50
SEED = 12
MODEL = str(example_path("corridor.json"))
VARIANTS = {"figures": [], "no-figures": ["--no-figures"]}


def argv(out: Path, variant: str) -> list[str]:
    return ["plan", MODEL, "--start=0.8,1.25", "--goal=8.75,8.3", "--reproducible", "--quiet",
            "--out", str(out), *VARIANTS[variant]]


def fork_run(args: list[str], log: Path) -> int:
    """Start ``bimnav`` in a forked child (stdout/stderr to ``log``); returns its pid."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        code = 99
        try:
            fd = os.open(log, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
            os.dup2(fd, 1)
            os.dup2(fd, 2)
            # pytest's capture replaced sys.stdout/stderr: write to the real descriptors instead
            sys.stdout = open(1, "w", closefd=False)
            sys.stderr = open(2, "w", closefd=False)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            from bimnav.cli import main

            code = main(args)
        finally:
            try:
                sys.stdout.flush()
                sys.stderr.flush()
            finally:
                os._exit(code)
    return pid


def wait(pid: int) -> tuple[str, int]:
    _, status = os.waitpid(pid, 0)
    if os.WIFSIGNALED(status):
        return "signal", os.WTERMSIG(status)
    return "exit", os.WEXITSTATUS(status)


def run_to_end(args: list[str], log: Path) -> float:
    t0 = time.perf_counter()
    how = wait(fork_run(args, log))
    assert how == ("exit", 0), f"{how}: {log.read_text()}"
    return time.perf_counter() - t0


def staging_leftovers(tmp: Path) -> list[Path]:
    return [p for p in tmp.rglob("*") if ".bimnav-staging." in p.name or p.name.endswith(".part")]


def test_kill_plan_at_random_points(tmp_path):
    from bimnav.cli import main

    assert main(argv(tmp_path / "warm", "no-figures")) == 0  # imports and kernels loaded before forking
    reference, duration = {}, {}
    for variant in VARIANTS:
        ref = tmp_path / f"ref-{variant}"
        duration[variant] = run_to_end(argv(ref, variant), tmp_path / "log")
        reference[variant] = snapshot(ref)
        assert "report.json" in reference[variant] and ".bimnav-files.json" in reference[variant]
    rng = random.Random(SEED)
    out = tmp_path / "runs" / "out"
    out.parent.mkdir()
    outcomes: Counter[str] = Counter()
    for trial in range(TRIALS):
        variant = rng.choice(list(VARIANTS))
        prior = rng.choice(["empty", "same", "other"])
        shutil.rmtree(out, ignore_errors=True)
        if prior != "empty":
            other = variant if prior == "same" else next(v for v in VARIANTS if v != variant)
            shutil.copytree(tmp_path / f"ref-{other}", out)
        before = snapshot(out)
        sig = signal.SIGKILL if trial % 2 == 0 else signal.SIGTERM
        pid = fork_run(argv(out, variant), tmp_path / "log")
        time.sleep(rng.uniform(0.0, 1.15 * duration[variant]))
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass
        how = wait(pid)
        after = snapshot(out)
        if after == before:
            state = "previous set kept" if before else "nothing new"
        else:
            assert after == reference[variant], (
                f"trial {trial} ({variant}, prior {prior}, {sig.name}, {how}): a partial set "
                f"{sorted(after)} is neither the previous {sorted(before)} nor the new one")
            state = "new complete set"
        if how == ("exit", 143):
            ended = "SIGTERM: clean abort, exit 143"
        elif how == ("exit", 0):
            ended = "finished before the signal"
        else:
            assert how == ("signal", sig), f"trial {trial}: {how}: {(tmp_path / 'log').read_text()}"
            ended = f"killed by {sig.name}"
        if how == ("exit", 143):
            assert (tmp_path / "log").read_text().strip().splitlines() == ["bimnav: terminated"]
        outcomes[f"{sig.name}: {ended}; {state}"] += 1
        run_to_end(argv(out, variant), tmp_path / "log")  # the next run succeeds ...
        assert snapshot(out) == reference[variant], f"trial {trial}: the next run differs from the reference"
        assert staging_leftovers(tmp_path / "runs") == [], f"trial {trial}: stale staging left"
    report = "\n".join(f"{n:3d}  {k}" for k, n in sorted(outcomes.items()))
    print(f"\n{TRIALS} kills of 'bimnav plan':\n{report}")
    assert sum(outcomes.values()) == TRIALS
