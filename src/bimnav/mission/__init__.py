"""Missions: the settings (:class:`MissionConfig`), the planner table, and :func:`run_mission`."""

from .config import DangerConfig, FloorConfig, MissionConfig, OutputConfig, RobotConfig, RouteConfig
from .live import LiveMap, parse_changes
from .plan import Plan, SearchParams, plan
from .registry import BASELINE, COMPARE_PLANNERS, PAPER_PLANNERS, PLANNERS, PlannerSpec, planner_label, planner_spec
from .run import (
           Floor,
           MissionResult,
           assess_families,
           cut_floor,
           floor_families,
           load_model,
           plan_floor,
           prepare_floor,
           run_mission,
)

__all__ = ["BASELINE", "COMPARE_PLANNERS", "DangerConfig", "Floor", "FloorConfig", "LiveMap", "parse_changes", "MissionConfig", "MissionResult",
           "OutputConfig", "PAPER_PLANNERS", "RouteConfig", "PLANNERS", "Plan", "PlannerSpec", "RobotConfig", "SearchParams",
           "assess_families", "cut_floor", "load_model", "floor_families", "plan", "plan_floor", "planner_label", "planner_spec",
           "prepare_floor", "run_mission"]
