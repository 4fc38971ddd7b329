"""What the commands share: the options that build a :class:`~bimnav.mission.MissionConfig`, progress.

Every option that is a setting maps to one field of the config (:data:`SETTINGS`). Options
left out keep the value of ``--config FILE`` (YAML/TOML), else the config's default, so a
command line only says what differs.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from typing import Any

from ..mission import MissionConfig

DEFAULTS = MissionConfig()

# argparse dest -> (config section, field); a section of None is a top-level field
SETTINGS: dict[str, tuple[str | None, str]] = {}


def progress_printer(quiet: bool = False) -> Callable[[str], None]:
    """A callable that prints timed progress lines to stderr (nothing when ``quiet``)."""
    t0 = time.perf_counter()

    def say(message: str) -> None:
        if not quiet:
            print(f"[{time.perf_counter() - t0:6.1f}s] {message}", file=sys.stderr, flush=True)

    return say


def parse_xy(text: str) -> tuple[float, float]:
    """``"X,Y"`` in metres -> (x, y)."""
    try:
        x, y = (float(v) for v in text.replace(" ", "").split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y in metres (e.g. 1.5,2.0), got {text!r}") from None
    return x, y


def parse_door(text: str) -> tuple[str, str]:
    """``NAME=open|closed`` -> (name, state)."""
    name, sep, state = text.rpartition("=")
    if not sep or state.lower() not in ("open", "closed") or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=open or NAME=closed, got {text!r}")
    return name, state.lower()


def parse_keep_out(text: str) -> tuple[float, float]:
    """``DANGER=METRES`` -> (danger, metres)."""
    d, sep, m = text.partition("=")
    try:
        if not sep:
            raise ValueError
        danger, metres = float(d), float(m)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected DANGER=METRES (e.g. 0.8=1.0), got {text!r}") from None
    return danger, metres


def parse_family_keep_out(text: str) -> tuple[str, float]:
    """``FAMILY=METRES`` -> (family, metres)."""
    name, sep, m = text.rpartition("=")
    try:
        if not sep or not name:
            raise ValueError
        return name, float(m)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected FAMILY=METRES (e.g. Forklift=2.0), got {text!r}") from None


def print_plan_warnings(plans: Any) -> None:
    """The plans' keep-out warnings, each once, as ``bimnav: warning: ...`` lines on stderr."""
    seen: dict[str, None] = {}
    for p in plans:
        for w in p.warnings:
            seen.setdefault(w, None)
    for w in seen:
        print(f"bimnav: warning: {w}", file=sys.stderr)


def add_safety_options(p: argparse.ArgumentParser) -> None:
    sf, n2 = DEFAULTS.safety, DEFAULTS.nav2
    g = p.add_argument_group("safety")
    rules = ", ".join(f"danger >= {d:g}: {m:g} m" for d, m in sf.keep_out)
    setting(g, "--keep-out", action="append", type=parse_keep_out, metavar="DANGER=METRES", section="safety",
            name="keep_out", help="keep every object of danger >= DANGER at least METRES from the robot's body, "
                                  f"as a hard constraint (repeatable; the strictest rule wins; default: {rules}; "
                                  "relaxed only where no route keeps it, with a warning)")
    setting(g, "--keep-out-family", action="append", type=parse_family_keep_out, metavar="FAMILY=METRES",
            section="safety", name="keep_out_families", help="keep-out margin for one family (repeatable)")
    setting(g, "--no-keep-out", action="store_const", const=(), dest="keep_out", section="safety", name="keep_out",
            help="no keep-out rules by danger (the default policy off)")
    setting(g, "--max-detour", type=float, metavar="F", section="safety", name="max_detour",
            help="detour budget: the least-exposure path at most (1+F) x the shortest that keeps the same margins "
                 "(runs the 'budget' planner)")
    g = p.add_argument_group("nav2 planner")
    setting(g, "--nav2-inflation-radius", type=float, section="nav2", name="inflation_radius_m",
            help=f"Nav2 inflation_radius, m (default {n2.inflation_radius_m})")
    setting(g, "--nav2-cost-scaling-factor", type=float, section="nav2", name="cost_scaling_factor",
            help=f"Nav2 inflation cost_scaling_factor (default {n2.cost_scaling_factor})")
    setting(g, "--nav2-cost-travel-multiplier", type=float, section="nav2", name="cost_travel_multiplier",
            help=f"Smac 2D cost_travel_multiplier (default {n2.cost_travel_multiplier})")


def default_of(section: str | None, name: str) -> Any:
    """The config default of a setting (for help texts)."""
    return getattr(getattr(DEFAULTS, section) if section else DEFAULTS, name)


def setting(group: Any, *flags: str, section: str | None, name: str, help: str, **kw: Any) -> None:
    """Add an option that sets ``MissionConfig.<section>.<name>``; its help names the default."""
    kw.setdefault("default", argparse.SUPPRESS)
    action = group.add_argument(*flags, help=help, **kw)
    SETTINGS[action.dest] = (section, name)


def add_config_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", metavar="FILE", help="YAML or TOML file of mission settings; options given here win")


def add_model_options(p: argparse.ArgumentParser) -> None:
    add_config_option(p)
    g = p.add_argument_group("floor plan")
    setting(g, "--storey", section="floor", name="storey",
            help="storey name or elevation in metres (default: the lowest with walkable space)")
    setting(g, "--resolution", type=float, section="floor", name="resolution_m",
            help=f"cell size in metres (default {DEFAULTS.floor.resolution_m})")
    setting(g, "--robot-height", type=float, section="robot", name="height_m",
            help=f"top of the robot's height band above the floor, m (default {DEFAULTS.robot.height_m})")
    setting(g, "--floor-clearance", type=float, section="robot", name="floor_clearance_m",
            help=f"bottom of the height band above the floor, m (default {DEFAULTS.robot.floor_clearance_m})")
    setting(g, "--step-height", type=float, section="robot", name="step_height_m",
            help=f"highest sill or step the robot drives over, m: an opening without a door whose bottom is "
                 f"this low is a passage (default {DEFAULTS.robot.step_height_m})")
    setting(g, "--door", action="append", type=parse_door, metavar="NAME=open|closed", section="floor",
            name="doors", help="door state by GlobalId, name or family ('*' for all); repeatable")
    setting(g, "--no-cache", action="store_const", const=False, dest="cache", section="floor", name="cache",
            help="do not read or write the on-disk geometry caches")
    g.add_argument("--quiet", "-q", action="store_true", help="no progress lines on stderr")


def add_mission_options(p: argparse.ArgumentParser, required: bool = True) -> None:
    g = p.add_argument_group("mission")
    g.add_argument("--start", type=parse_xy, required=required, metavar="X,Y", help="start, world metres")
    g.add_argument("--goal", type=parse_xy, required=required, metavar="X,Y", help="goal, world metres")
    add_robot_option(g)


def parse_lift(text: str) -> tuple[str, str]:
    """``NAME=on|off`` -> (name, state)."""
    name, sep, state = text.rpartition("=")
    if not sep or state.lower() not in ("on", "off") or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=on or NAME=off, got {text!r}")
    return name, state.lower()


def add_route_options(p: argparse.ArgumentParser) -> None:
    """``--start-storey``/``--goal-storey`` and the transition settings of routes across storeys."""
    r = DEFAULTS.route
    g = p.add_argument_group("across storeys (docs/multistorey.md)")
    g.add_argument("--start-storey", metavar="NAME", default=None,
                   help="storey of --start (name or elevation); with --goal-storey on another storey the "
                        "route goes through lifts, ramps (and stairs with --stairs)")
    g.add_argument("--goal-storey", metavar="NAME", default=None, help="storey of --goal")
    setting(g, "--lift", action="append", type=parse_lift, metavar="NAME=on|off", section="route", name="lifts",
            help="lift state by name, GlobalId or family ('*' for all); repeatable")
    setting(g, "--lift-cost", type=float, section="route", name="lift_cost_m",
            help=f"a lift ride in metres-equivalent: waiting + travel (default {r.lift_cost_m}, plus "
                 f"{r.lift_per_storey_m} per storey)")
    setting(g, "--max-ramp-slope", type=float, section="route", name="max_ramp_slope",
            help=f"steepest ramp the robot drives, rise/run (default {r.max_ramp_slope:.4f} = 1:12)")
    setting(g, "--stairs", action="store_const", const=True, section="route", name="stairs",
            help="the robot climbs stairs: stairs join storeys too")


def add_robot_option(g: Any) -> None:
    setting(g, "--robot-radius", type=float, section="robot", name="radius_m",
            help=f"robot radius in metres (default {DEFAULTS.robot.radius_m})")


def add_output_options(p: argparse.ArgumentParser, *, exports: bool = False) -> None:
    g = p.add_argument_group("outputs")
    setting(g, "--reproducible", action="store_const", const=True, section="outputs", name="reproducible",
            help="write timings as 0 so repeated runs are byte-identical")
    setting(g, "--no-figures", action="store_const", const=False, dest="figures", section="outputs", name="figures",
            help="write no pictures (faster; for services and batches)")
    if exports:
        setting(g, "--export", choices=["nav2"], action="append", section="outputs", name="exports",
                help="also write Nav2-ready files")


def add_planner_options(p: argparse.ArgumentParser) -> None:
    f, s = DEFAULTS.fields, DEFAULTS.search
    g = p.add_argument_group("potential field")
    setting(g, "--k-rep", type=float, section="fields", name="k_rep", help=f"repulsive strength (default {f.k_rep})")
    setting(g, "--decay", type=float, section="fields", name="decay_m",
            help=f"repulsive decay length lambda, m (default {f.decay_m})")
    setting(g, "--k-att", type=float, section="fields", name="k_att", help=f"attractive coefficient (default {f.k_att})")
    setting(g, "--smoothing", type=float, section="fields", name="smoothing_sigma_m",
            help=f"Gaussian smoothing sigma in metres, 0 = off (default {f.smoothing_sigma_m})")
    setting(g, "--default-danger", type=float, section="fields", name="default_danger",
            help=f"coefficient of objects without an assessed danger (default {f.default_danger})")
    setting(g, "--field-sign", choices=["standard", "paper"], section="fields", name="sign",
            help="standard: U_att + sum U_rep (default); paper: the paper's literal sum U_rep - U_att")
    setting(g, "--attraction", choices=["geodesic", "euclidean"], section="fields", name="attraction",
            help="D_goal of the attraction: walking distance round walls (default) or the paper's straight line")
    setting(g, "--detour-weight", type=float, section="fields", name="detour_weight",
            help=f"walking distance: a metre counts 1 + this x U_rep, so the pull leads round danger "
                 f"(default {f.detour_weight}; 0 = plain walking distance)")
    add_safety_options(p)
    g = p.add_argument_group("search")
    setting(g, "--w1", type=float, section="search", name="w1", help=f"MHA* heuristic inflation (default {s.w1})")
    setting(g, "--w2", type=float, section="search", name="w2", help=f"MHA* inadmissible/anchor factor (default {s.w2})")
    setting(g, "--variant", choices=["shared", "independent"], section="search", name="variant",
            help=f"MHA* variant (default {s.variant})")
    setting(g, "--heuristic", choices=["euclidean", "octile", "geodesic"], section="search", name="heuristic",
            help=f"A* and cost-aware A* heuristic (default {s.heuristic}, the paper's; geodesic: walking "
                 "distance, same paths, faster on large floors of rooms)")
    setting(g, "--anchor", choices=["euclidean", "geodesic"], section="search", name="anchor",
            help=f"MHA* anchor heuristic: straight line or walking distance (default {s.anchor})")
    setting(g, "--apf-weight", type=float, section="search", name="apf_weight",
            help=f"weight of U_rep in the MHA* mix heuristic (default {s.apf_weight})")
    setting(g, "--alpha", type=float, section="search", name="alpha",
            help=f"cost-aware A*: length x (1 + alpha x U_rep) (default {s.alpha})")
    setting(g, "--corner-cutting", action="store_const", const=True, section="search", name="allow_corner_cutting",
            help="allow diagonal steps past obstacle corners")
    setting(g, "--max-expansions", type=int, section="search", name="max_expansions",
            help="stop after this many expansions")
    setting(g, "--time-budget", type=float, section="search", name="time_budget_s",
            help="stop after this many seconds of search")


def read_context_file(path: str) -> str | None:
    """The text of ``--context-file`` (bounded: a regular UTF-8 file of at most MAX_CONTEXT_BYTES)."""
    from .._readers import MAX_CONTEXT_BYTES, read_text

    return read_text(path, "the context file", MAX_CONTEXT_BYTES, "MAX_CONTEXT_BYTES").strip() or None


def mission_config(args: argparse.Namespace, **top: Any) -> MissionConfig:
    """The :class:`MissionConfig` of a command line: ``--config`` (if any), then each option given.

    ``top`` sets top-level fields the command decides (``planners``, ``baseline``).
    """
    base = MissionConfig.from_file(args.config) if getattr(args, "config", None) else MissionConfig()
    sections: dict[str, dict[str, Any]] = {}
    values: dict[str, Any] = dict(top)
    for dest, (section, name) in SETTINGS.items():
        if not hasattr(args, dest):
            continue
        value = getattr(args, dest)
        if name == "context_file":
            section, name, value = "danger", "context", read_context_file(value)
        if name in ("doors", "exports", "keep_out", "keep_out_families", "lifts"):
            value = tuple(value)
        if section is None:
            values[name] = value
        else:
            sections.setdefault(section, {})[name] = value
    return base.with_(**sections, **values)
