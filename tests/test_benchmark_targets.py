"""The benchmark's target table: ratios and PASS/FAIL from measured rows (no timing here)."""

from benchmarks.targets import print_targets, search_targets, target


def test_target_ratio_and_verdict():
    row = target("x", 3.0, 1.0, 2.0, "a", "b", offset=0.5)
    assert row["ratio"] == 2.0 and row["pass"] is True
    assert target("y", 3.0, 1.0, 1.5, "a", "b")["pass"] is False


def test_search_targets_pair_the_planners_of_one_case(capsys):
    rows = [{"kind": "plan", "case": f"office-{n}", "planner": p, "median_s": t}
            for n in (1000, 2000) for p, t in (("astar", 1.0), ("pyastar2d", 1.0), ("cost_astar", 1.2),
                                               ("mission-mha", 2.5))]
    out = search_targets(rows)
    names = [r["target"] for r in out]
    assert len(out) == 5 and all(r["pass"] for r in out)
    assert any("mission" in n and "2000" in n for n in names)
    print_targets(out)
    assert capsys.readouterr().out.count("PASS") == 5
