"""The full artificial potential field of a mission, with its parameters."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import Field

from .._settings import Settings
from ..search.geodesic import MAX_DENSITY
from .attractive import Attraction, goal_distance, walking_distance
from .repulsive import repulsive_field
from .smoothing import smooth

#: Smallest decay length accepted (metres): below it exp(-D/lambda) underflows to 0 one cell
#: away and 0/0 at contact, and the field would carry no information.
MIN_DECAY_M = 1e-3


class FieldParams(Settings):
    """Potential-field settings (metres throughout).

    ``sign="standard"`` builds ``U = U_att + sum U_rep``: low near the goal and away from
    objects, so following it downhill leads to the goal. The paper writes
    ``F_total = sum k_i F_r,i - F_a``, which *rewards* distance from the goal when used as a
    heuristic; ``sign="paper"`` reproduces it literally for comparison.

    ``attraction="geodesic"`` measures D_goal as the walking distance over the free floor
    instead of the paper's straight line: a straight-line pull points into any room that lies
    towards the goal, so on a floor of rooms the field has a local minimum behind every wall
    (the classic failure of potential fields) and a search guided by it floods dead ends.
    Each metre of that walk counts ``1 + detour_weight * U_rep`` (the smoothed repulsive
    potential, capped at 1000), so the pull also leads round a cluster of dangerous objects
    when a detour is cheap, as a cost-aware planner would. ``attraction="euclidean"`` is the
    paper's field.
    """

    k_rep: float = Field(1.0, gt=0, le=1e6, description="repulsive strength (metres of detour per unit danger at contact)")
    decay_m: float = Field(0.3, ge=MIN_DECAY_M, le=100, description="decay length lambda of exp(-D/lambda), metres")
    epsilon: float = Field(1e-3, gt=0, lt=1, description="cut-off below which a repulsive term is dropped")
    k_att: float = Field(1.0, ge=0, le=1e6, description="attractive coefficient of 0.5*k_att*D_goal")
    smoothing_sigma_m: float = Field(0.5, ge=0, le=100, description="Gaussian smoothing sigma, metres (0 = off)")
    default_danger: float = Field(0.5, ge=0, le=1, description="danger coefficient of objects with none assessed (the paper's 0.5)")
    boundary_danger: float = Field(0.2, ge=0, le=1, description="danger of the floor's edge when danger-weighted (static structure)")
    sign: Literal["standard", "paper"] = "standard"
    attraction: Attraction = Field("geodesic", description="D_goal: walking distance round walls ('geodesic', no dead-end minima) or the paper's straight line ('euclidean')")
    detour_weight: float = Field(0.5, ge=0, le=100, description="geodesic D_goal: a metre walked counts 1 + detour_weight * U_rep, so the pull leads round dangerous objects too (0: plain walking distance)")


@dataclass
class PotentialFields:
    """Field arrays (float32, same shape as the grid), ready to plot or export.

    ``attractive`` and ``total`` are computed when read (a plan keeps its fields, and a
    2000 x 2000 array is 16 MB).
    """

    repulsive: np.ndarray  # sum of per-object terms, before smoothing
    repulsive_smoothed: np.ndarray  # after Gaussian smoothing (is repulsive when sigma is 0)
    goal_distance: np.ndarray  # D_goal in metres, as the attraction measures it
    walk_length: np.ndarray  # metres of the walk D_goal measures (is goal_distance unless danger-weighted)
    reached: np.ndarray | None  # where the walk reaches (None: straight-line attraction, everywhere)
    params: FieldParams

    @property
    def attractive(self) -> np.ndarray:
        """``0.5 * k_att * D_goal``."""
        return np.float32(0.5 * self.params.k_att) * self.goal_distance

    @property
    def total(self) -> np.ndarray:
        """``attractive + repulsive_smoothed``, or the paper's ``repulsive_smoothed - attractive``."""
        att = self.attractive
        return att + self.repulsive_smoothed if self.params.sign == "standard" else self.repulsive_smoothed - att


def repulsive_potential(labels: np.ndarray, coefficients: Mapping[int, float], resolution: float,
                        params: FieldParams) -> tuple[np.ndarray, np.ndarray]:
    """The summed per-object repulsive potential before and after ``params``' smoothing.

    The one place that turns labels and coefficients into ``sum k_rep c_i exp(-D_i/lambda)``:
    the planners and the Nav2 danger mask both read it.
    """
    rep = repulsive_field(labels, coefficients, resolution, k_rep=params.k_rep, decay=params.decay_m,
                          epsilon=params.epsilon)
    rep_s = smooth(rep, params.smoothing_sigma_m, resolution) if params.smoothing_sigma_m > 0 else rep
    return rep, rep_s


def build_fields(labels: np.ndarray, goal: tuple[int, int], coefficients: Mapping[int, float],
                 resolution: float, params: FieldParams | None = None, *,
                 walkable: np.ndarray | None = None, allow_corner_cutting: bool = False,
                 repulsive: tuple[np.ndarray, np.ndarray] | None = None) -> PotentialFields:
    """Repulsive, smoothed and attractive fields for a goal cell.

    Parameters
    ----------
    labels
        Object id per cell (:attr:`bimnav.grid.Grid.labels`).
    goal
        Goal cell (row, col).
    coefficients
        Danger coefficient per object id that emits a repulsive potential.
    resolution
        Metres per cell.
    walkable
        Where the robot may be (the configuration space), for the walking distance of
        ``attraction="geodesic"``; default: the unlabelled cells (``labels < 0``).
    allow_corner_cutting
        Whether that walk may cut corners, as the search does.
    repulsive
        ``(repulsive, repulsive_smoothed)`` already computed for ``labels``, ``coefficients``
        and ``params`` (kept by a live map); skips :func:`repulsive_potential`.
    """
    params = params if params is not None else FieldParams()
    rep, rep_s = repulsive if repulsive is not None else repulsive_potential(labels, coefficients, resolution, params)
    if params.attraction == "geodesic":
        free = labels < 0 if walkable is None else walkable
        cost = None
        if params.detour_weight > 0:
            cost = np.minimum(1.0 + params.detour_weight * rep_s.astype(np.float64), MAX_DENSITY)
        dist, walk, reached = walking_distance(free, goal, resolution, cost=cost,
                                               allow_corner_cutting=allow_corner_cutting)
    else:
        dist = walk = goal_distance(labels.shape, goal, resolution)
        reached = None
    return PotentialFields(repulsive=rep, repulsive_smoothed=rep_s, goal_distance=dist, walk_length=walk,
                           reached=reached, params=params)
