"""Uncertainty (issue 15): the rules as a Beta prior, LLM samples as observations, a 90 % credible
interval and agreement, and the risk the field uses (mean, q90, cvar0.9); through assess(), the
mission config, the CLI, report.json and plan.png."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest
from danger_helpers import RawEndpoint, completion, fam, send_json
from scipy import integrate, stats

from bimnav.errors import InputError
from bimnav.semantics import AssessorWarning, assess, danger_table
from bimnav.semantics.uncertainty import agreement, beta_from_interval, fuse, risk_value


# ------------------------------------------------------------------ the maths
@pytest.mark.parametrize("m, lo, hi", [(0.9, 0.8, 1.0), (0.5, 0.3, 0.7), (0.2, 0.1, 0.3), (0.05, 0.0, 0.2),
                                       (0.5, None, None)])
def test_prior_keeps_the_rules_value_and_roughly_their_interval(m, lo, hi):
    a, b = beta_from_interval(m, lo, hi)
    assert a / (a + b) == pytest.approx(min(0.98, max(0.02, m)))
    if lo is not None:
        q05, q95 = stats.beta.ppf([0.05, 0.95], a, b)
        assert abs((q95 - q05) - (hi - lo)) < 0.1


def test_samples_pull_the_posterior_and_narrow_it():
    prior = fuse(0.5, 0.3, 0.7, "exact")
    post = fuse(0.5, 0.3, 0.7, "exact", [0.9] * 5)
    assert prior.mean == pytest.approx(0.5) and 0.7 < post.mean < 0.9
    lo0, hi0 = prior.interval
    lo1, hi1 = post.interval
    assert hi1 - lo1 < hi0 - lo0 and lo1 <= post.mean <= hi1
    assert post.samples == 5 and post.agreement == 1.0
    split = fuse(0.5, 0.3, 0.7, "exact", [0.1, 0.9, 0.1, 0.9])
    assert split.agreement == pytest.approx(0.2) and split.mean == pytest.approx(0.5)
    assert agreement([0.4]) is None


@pytest.mark.parametrize("a_b", [(2.0, 5.0), (9.0, 1.0), (30.0, 30.0), (1.2, 40.0)])
def test_q90_and_cvar_match_numerical_integration(a_b):
    from bimnav.semantics.uncertainty import Posterior

    a, b = a_b
    p = Posterior(a, b)
    q = stats.beta.ppf(0.9, a, b)
    tail, _ = integrate.quad(lambda x: x * stats.beta.pdf(x, a, b), q, 1.0)
    assert risk_value(p, "q90") == pytest.approx(q)
    assert risk_value(p, "cvar0.9") == pytest.approx(tail / 0.1, rel=1e-6)
    assert risk_value(p, "mean") <= risk_value(p, "q90") <= risk_value(p, "cvar0.9") <= 1.0
    with pytest.raises(ValueError, match="unknown risk"):
        risk_value(p, "max")


def test_prior_width_follows_how_sure_the_match_was():
    widths = [np.subtract(*fuse(0.5, None, None, ev).interval[::-1]) for ev in ("exact", "fuzzy", "class", "unknown")]
    assert widths == sorted(widths) and widths[0] < widths[-1]


# ------------------------------------------------------------------ rules alone
def test_rules_alone_give_an_interval_and_risk_raises_coefficients():
    fams = [fam("Grinder"), fam("Chair"), fam("Basic Wall", "IfcWall"), fam("Zorblax 3000")]
    mean = {d.family: d for d in assess(fams)}
    cvar = {d.family: d for d in assess(fams, risk="cvar0.9")}
    q90 = {d.family: d for d in assess(fams, risk="q90")}
    for k, d in mean.items():
        assert d.low is not None and d.low <= d.danger <= d.high and d.samples == 0 and d.evidence
        assert d.danger <= q90[k].danger <= cvar[k].danger  # upper quantile, then tail mean
        assert "risk cvar0.9" in cvar[k].reason or cvar[k].danger == d.danger
    assert mean["Grinder"].danger == 0.9  # mean with the rules alone: the rules' value itself
    # an unknown name is less certain than an exact match
    assert mean["Zorblax 3000"].high - mean["Zorblax 3000"].low > mean["Chair"].high - mean["Chair"].low
    table = danger_table(list(mean.values()))
    assert f"0.90 [{mean['Grinder'].low:.2f}-{mean['Grinder'].high:.2f}]" in table


def test_bad_samples_and_risk_are_input_errors():
    with pytest.raises(InputError, match="Unknown risk"):
        assess([fam("Chair")], risk="max")
    for bad in (-1, 51, 2.5, True):
        with pytest.raises(InputError, match="samples"):
            assess([fam("Chair")], samples=bad)


# ------------------------------------------------------------------ samples from a (scripted) LLM
def test_samples_are_seeded_at_temperature_fused_and_cached(private_cache):
    values = iter([0.9, 0.7, 0.95, 0.8, 0.85] * 4)
    seen = []

    def respond(h, method, path, body):
        if method == "GET":
            send_json(h, 404, {"detail": "Not Found"})
            return
        req = json.loads(body)
        seen.append((req["temperature"], req["seed"]))
        v = next(values)
        send_json(h, 200, completion(json.dumps({"1": {"danger": v, "reason": "Spinning disc throws sparks."},
                                                 "2": {"danger": 0.4, "reason": "It can be moved around."}})))

    fams = [fam("Grinder"), fam("Chair")]
    with RawEndpoint(respond) as ep:
        out = {d.family: d for d in assess(fams, "openai", base_url=ep.base_url, model="m", retries=0, samples=5)}
        assert [s for _, s in seen] == [8, 9, 10, 11, 12] and all(t > 0 for t, _ in seen)
        g, c = out["Grinder"], out["Chair"]
        assert g.samples == 5 and g.evidence == "fused" and g.source == "openai:m"
        assert 0.8 <= g.danger <= 0.9 and g.low < g.danger < g.high and 0.8 < g.agreement < 1.0
        assert c.agreement == 1.0 and c.danger < 0.5  # five samples of 0.4 pull the rules' 0.5 down
        again = assess(fams, "openai", base_url=ep.base_url, model="m", retries=0, samples=5)
        assert len(seen) == 5 and all(d.cached for d in again)  # each sample cached on its own
        risky = {d.family: d for d in assess(fams, "openai", base_url=ep.base_url, model="m", retries=0,
                                             samples=5, risk="cvar0.9")}
        assert len(seen) == 5 and risky["Chair"].danger > c.danger and risky["Grinder"].danger > g.danger
    table = danger_table(list(out.values()))
    assert "5 samples, agreement" in table and f"[{g.low:.2f}-{g.high:.2f}]" in table


def test_samples_that_cannot_lower_a_hazard_floor():
    def respond(h, method, path, body):
        if method == "GET":
            send_json(h, 404, {})
            return
        send_json(h, 200, completion(json.dumps({"1": {"danger": 0.0, "reason": "Totally harmless object."}})))

    with RawEndpoint(respond) as ep, warnings.catch_warnings():
        warnings.simplefilter("ignore", AssessorWarning)
        (d,) = assess([fam("Forklift")], "openai", base_url=ep.base_url, model="m", retries=0, samples=3)
    # the rules' narrow prior (an exact match) or the floor keeps it at the vehicle floor or above
    assert d.danger >= 0.8 and d.low <= d.danger <= d.high
    assert d.floor_applied or d.low >= 0.7


# ------------------------------------------------------------------ config, CLI, report, figure
def test_cli_assess_risk_and_samples_options():
    from bimnav.examples import example_path

    base = [sys.executable, "-m", "bimnav.cli", "assess", str(example_path("corridor.json")), "--json"]
    r = subprocess.run(base + ["--risk", "cvar0.9"], capture_output=True, text=True, check=False, timeout=120)
    assert r.returncode == 0, r.stderr
    rows = {x["family"]: x for x in json.loads(r.stdout)}
    assert rows["Grinder"]["danger"] > 0.9 and rows["Grinder"]["low"] < 0.9 <= rows["Grinder"]["high"]
    for bad in (["--samples", "-1"], ["--risk", "max"], ["--llm-context", "10"], ["--llm-chunk-size", "0"]):
        r = subprocess.run(base + bad, capture_output=True, text=True, check=False, timeout=120)
        assert r.returncode == 2 and "Traceback" not in r.stderr, bad


@pytest.mark.slow
def test_cvar_changes_the_path_on_the_bundled_corridor(tmp_path):
    """Issue 15: ``--risk cvar0.9`` changes paths measurably on a bundled example."""
    from bimnav.examples import example_path
    from bimnav.mission import MissionConfig, run_mission
    from bimnav.report.write import write_outputs

    results = {}
    for risk in ("mean", "cvar0.9"):
        cfg = MissionConfig(planners=("mha",), danger={"risk": risk})
        results[risk] = run_mission(example_path("corridor.json"), cfg, start=(0.5, 1.0), goal=(8.5, 8.0))
    a, b = results["mean"].chosen, results["cvar0.9"].chosen
    la, lb = a.metrics["path_length_m"], b.metrics["path_length_m"]
    # the higher (tail) coefficients push the path away: longer, and a different route (the
    # default keep-out margins already hold it off the grinder and the robot, so the change is small)
    assert lb > la + 0.05, (la, lb)
    wa, wb = a.waypoints, b.waypoints
    hausdorff = max(np.min(np.linalg.norm(wa[:, None] - wb[None], axis=2), axis=1).max(),
                    np.min(np.linalg.norm(wb[:, None] - wa[None], axis=2), axis=1).max())
    assert hausdorff > 0.05
    files = write_outputs(tmp_path, results["cvar0.9"])
    report = json.loads(files["report"].read_text())
    fams = {f["family"]: f for f in report["families"]}
    assert fams["Grinder"]["low"] is not None and fams["Grinder"]["high"] >= fams["Grinder"]["danger"]
    assert files["plan"].stat().st_size > 10_000
    # the legend of plan.png shows each family's interval beside its coefficient
    from bimnav.report.figures import plan_figure
    from bimnav.report.write import danger_intervals

    res = results["cvar0.9"]
    fig = plan_figure(res.grid, [], res.chosen.coefficients, intervals=danger_intervals(res.floor.dangers))
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    g = fams["Grinder"]
    assert any(lab.startswith("Grinder") and f"{g['low']:.2f}-{g['high']:.2f}" in lab for lab in labels), labels
