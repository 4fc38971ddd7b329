"""Options and steps shared by the commands: model, mission, fields, search, progress."""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

from ..errors import InputError
from ..fields import FieldParams
from ..pipeline import SearchParams


def progress_printer(quiet: bool = False):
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


def add_model_options(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("floor plan")
    g.add_argument("--storey", help="storey name or elevation in metres (default: the lowest with walkable space)")
    g.add_argument("--resolution", type=float, default=0.05, help="cell size in metres (default 0.05)")
    g.add_argument("--robot-height", type=float, default=1.0, help="top of the robot's height band above the floor, m")
    g.add_argument("--floor-clearance", type=float, default=0.05, help="bottom of the height band above the floor, m")
    g.add_argument("--door", action="append", type=parse_door, default=[], metavar="NAME=open|closed",
                   help="door state by GlobalId, name or family ('*' for all); repeatable")
    g.add_argument("--no-cache", action="store_true", help="do not use the on-disk geometry cache")
    g.add_argument("--quiet", "-q", action="store_true", help="no progress lines on stderr")


def add_mission_options(p: argparse.ArgumentParser, required: bool = True) -> None:
    g = p.add_argument_group("mission")
    g.add_argument("--start", type=parse_xy, required=required, metavar="X,Y", help="start, world metres")
    g.add_argument("--goal", type=parse_xy, required=required, metavar="X,Y", help="goal, world metres")
    g.add_argument("--robot-radius", type=float, default=0.2, help="robot radius in metres (default 0.2)")


def add_planner_options(p: argparse.ArgumentParser) -> None:
    f = FieldParams()
    s = SearchParams()
    g = p.add_argument_group("potential field")
    g.add_argument("--k-rep", type=float, default=f.k_rep, help=f"repulsive strength (default {f.k_rep})")
    g.add_argument("--decay", type=float, default=f.decay_m, help=f"repulsive decay length lambda, m (default {f.decay_m})")
    g.add_argument("--k-att", type=float, default=f.k_att, help=f"attractive coefficient (default {f.k_att})")
    g.add_argument("--smoothing", type=float, default=f.smoothing_sigma_m,
                   help=f"Gaussian smoothing sigma in metres, 0 = off (default {f.smoothing_sigma_m})")
    g.add_argument("--default-danger", type=float, default=f.default_danger,
                   help=f"coefficient of objects without an assessed danger (default {f.default_danger})")
    g.add_argument("--field-sign", choices=["standard", "paper"], default="standard",
                   help="standard: U_att + sum U_rep; paper: the paper's literal sum U_rep - U_att")
    g.add_argument("--attraction", choices=["geodesic", "euclidean"], default=f.attraction,
                   help="D_goal of the attraction: walking distance round walls (default) or the paper's straight line")
    g.add_argument("--detour-weight", type=float, default=f.detour_weight,
                   help=f"walking distance: a metre counts 1 + this x U_rep, so the pull leads round danger "
                        f"(default {f.detour_weight}; 0 = plain walking distance)")
    g = p.add_argument_group("search")
    g.add_argument("--w1", type=float, default=s.w1, help=f"MHA* heuristic inflation (default {s.w1})")
    g.add_argument("--w2", type=float, default=s.w2, help=f"MHA* inadmissible/anchor factor (default {s.w2})")
    g.add_argument("--variant", choices=["shared", "independent"], default=s.variant, help="MHA* variant")
    g.add_argument("--heuristic", choices=["euclidean", "octile", "geodesic"], default=s.heuristic,
                   help=f"A* and cost-aware A* heuristic (default {s.heuristic}, the paper's; geodesic: walking "
                        "distance, same paths, faster on large floors of rooms)")
    g.add_argument("--anchor", choices=["euclidean", "geodesic"], default=s.anchor,
                   help=f"MHA* anchor heuristic: straight line or walking distance (default {s.anchor})")
    g.add_argument("--apf-weight", type=float, default=s.apf_weight, help="weight of U_rep in the MHA* mix heuristic")
    g.add_argument("--alpha", type=float, default=s.alpha, help="cost-aware A*: length x (1 + alpha x U_rep)")
    g.add_argument("--corner-cutting", action="store_true", help="allow diagonal steps past obstacle corners")
    g.add_argument("--max-expansions", type=int, default=None, help="stop after this many expansions")
    g.add_argument("--time-budget", type=float, default=None, help="stop after this many seconds of search")


def _valid(model, values: dict[str, Any], what: str):
    from pydantic import ValidationError

    try:
        return model(**values)
    except ValidationError as exc:
        err = exc.errors()[0]
        raise InputError(f"invalid {what} option {err['loc'][0]}: {err['msg']}") from None


def field_params(args: argparse.Namespace) -> FieldParams:
    return _valid(FieldParams, dict(k_rep=args.k_rep, decay_m=args.decay, k_att=args.k_att,
                                    smoothing_sigma_m=args.smoothing, default_danger=args.default_danger,
                                    sign=args.field_sign, attraction=args.attraction,
                                    detour_weight=args.detour_weight), "field")


def search_params(args: argparse.Namespace) -> SearchParams:
    return _valid(SearchParams, dict(w1=args.w1, w2=args.w2, variant=args.variant, anchor=args.anchor,
                                     heuristic=args.heuristic, apf_weight=args.apf_weight,
                                     alpha=args.alpha, allow_corner_cutting=args.corner_cutting,
                                     max_expansions=args.max_expansions, time_budget_s=args.time_budget), "search")


def load_floorplan(args: argparse.Namespace, say):
    """Load the model named by ``args.model`` and rasterise its storey; returns (scene, grid)."""
    from ..floorplan import Band, floorplan
    from ..io import load

    say(f"loading {args.model}")
    options: dict[str, Any] = {}
    if str(args.model).lower().endswith(".ifc"):
        options = {"progress": not args.quiet, "cache": not args.no_cache}
    scene = load(args.model, **options)
    if not (0 <= args.floor_clearance < args.robot_height <= 20):
        raise InputError("the height band needs 0 <= --floor-clearance < --robot-height <= 20 m")
    say("building the floor plan")
    grid = floorplan(scene, storey=args.storey, resolution=args.resolution,
                     band=Band(height=args.robot_height, clearance=args.floor_clearance),
                     door_states=dict(args.door) or None, progress=say)
    if grid.storey:
        say(f"storey {grid.storey!r}: {grid.shape[0]} x {grid.shape[1]} cells at {grid.resolution} m")
    return scene, grid
