"""Every bad input gives a specific exception in the library and one clear line + exit code 2 at the CLI,
and leaves no output that looks complete."""

from __future__ import annotations

import warnings

import pytest
from badinput_corpus import (
    CASES,
    HOSTILE,
    Case,
    cli_argv,
    good_sets,
    run_library,
    setup_out,
    snapshot,
)

from bimnav.cli import main
from bimnav.errors import BimnavError

IDS = [c.id for c in CASES]


def test_the_corpus_is_big_and_unique():
    assert len(CASES) >= 40 + 60
    assert len(HOSTILE) >= 60
    assert len(set(IDS)) == len(IDS)


@pytest.fixture(scope="session")
def previous_sets(tmp_path_factory):
    """Complete output sets of plan, export and floorplan, for the cases that start from one."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return good_sets(tmp_path_factory.mktemp("good-sets"))


def leftovers(tmp_path, out, before: dict) -> list[str]:
    """What a failed run must not leave: *.part files, staging folders, a new report.json, and any
    change in the output folder (it must hold exactly what it held before: nothing new, or the
    previous complete set)."""
    bad = [str(p) for p in tmp_path.rglob("*.part")]
    bad += [str(p) for p in tmp_path.rglob("*.bimnav-staging.*")]
    bad += [str(p) for p in tmp_path.rglob("report.json")
            if p.is_file() and not (p.parent == out and "report.json" in before)]
    after = snapshot(out)
    if after != before:
        changed = sorted(k for k in set(after) | set(before) if after.get(k, b"?") != before.get(k, b"?"))
        bad += [f"{out}/{k} changed" for k in changed]
    return bad


def _setup(case: Case, tmp_path, request):
    previous = request.getfixturevalue("previous_sets") if case.options.get("previous") else None
    out = setup_out(case, tmp_path, previous)
    return out, snapshot(out)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_library_raises_the_specific_error(case: Case, tmp_path, request):
    expected = case.lib_exc or case.exc
    out, before = _setup(case, tmp_path, request)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with pytest.raises(Exception) as info:
            run_library(case, tmp_path)
    err = info.value
    assert type(err) is expected, f"{case.id}: got {type(err).__name__}: {err}"
    if isinstance(err, BimnavError):
        assert case.fragment.lower() in str(err).lower(), f"{case.id}: {err}"
        assert "\n" not in str(err)
    assert leftovers(tmp_path, out, before) == []


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_cli_says_one_line_and_exits_2(case: Case, tmp_path, capsys, request):
    out, before = _setup(case, tmp_path, request)
    argv = cli_argv(case, tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(argv)
    _, err = capsys.readouterr()
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert code == 2, f"{case.id}: exit {code}, stderr {err!r}"
    assert len(lines) == 1 and lines[0].startswith("bimnav: error:"), f"{case.id}: {err!r}"
    assert case.fragment.lower() in lines[0].lower(), f"{case.id}: {lines[0]}"
    assert leftovers(tmp_path, out, before) == []


def test_samplehouse4_in_millimetres_plans_in_metres(shared_ifc, tmp_path, capsys):
    """Not bad input but a classic trap: a mm model must give a metric floor plan and a path."""
    import bimnav

    scene = bimnav.load(shared_ifc["samplehouse"], progress=False)
    grid = bimnav.floorplan(scene, storey="Ground Floor", resolution=0.05)
    x0, x1, y0, y1 = grid.extent
    assert 5 < x1 - x0 < 30 and 3 < y1 - y0 < 30  # a house, not a 1000x-too-big one
    assert 20 < grid.walkable.sum() * 0.05 ** 2 < 300  # square metres of floor
    code = main(["export", str(shared_ifc["samplehouse"]), "--storey", "Ground Floor", "--out", str(tmp_path / "o"),
                 "--quiet"])
    assert code == 0, capsys.readouterr().err
    back = bimnav.floorplan(bimnav.load(tmp_path / "o" / "map.yaml"))
    assert (back.walkable == grid.walkable).all()
