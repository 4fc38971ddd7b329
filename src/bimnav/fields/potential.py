"""The full artificial potential field of a mission, with its parameters."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from .attractive import attractive_field
from .repulsive import repulsive_field
from .smoothing import smooth


class FieldParams(BaseModel):
    """Potential-field settings (metres throughout).

    ``sign="standard"`` builds ``U = U_att + sum U_rep``: low near the goal and away from
    objects, so following it downhill leads to the goal. The paper writes
    ``F_total = sum k_i F_r,i - F_a``, which *rewards* distance from the goal when used as a
    heuristic; ``sign="paper"`` reproduces it literally for comparison.
    """

    model_config = ConfigDict(extra="forbid")

    k_rep: float = Field(1.0, gt=0, le=1e6, description="repulsive strength (metres of detour per unit danger at contact)")
    decay_m: float = Field(0.3, gt=0, le=100, description="decay length lambda of exp(-D/lambda), metres")
    epsilon: float = Field(1e-3, gt=0, lt=1, description="cut-off below which a repulsive term is dropped")
    k_att: float = Field(1.0, ge=0, le=1e6, description="attractive coefficient of 0.5*k_att*D_goal")
    smoothing_sigma_m: float = Field(0.5, ge=0, le=100, description="Gaussian smoothing sigma, metres (0 = off)")
    default_danger: float = Field(0.5, ge=0, le=1, description="danger coefficient of objects with none assessed (the paper's 0.5)")
    boundary_danger: float = Field(0.2, ge=0, le=1, description="danger of the floor's edge when danger-weighted (static structure)")
    sign: Literal["standard", "paper"] = "standard"


@dataclass
class PotentialFields:
    """Field arrays (float32, same shape as the grid), ready to plot or export."""

    repulsive: np.ndarray  # sum of per-object terms, before smoothing
    repulsive_smoothed: np.ndarray  # after Gaussian smoothing (== repulsive when sigma is 0)
    attractive: np.ndarray
    total: np.ndarray  # attractive + repulsive_smoothed (or the paper's sign)
    params: FieldParams


def build_fields(labels: np.ndarray, goal: tuple[int, int], coefficients: Mapping[int, float],
                 resolution: float, params: FieldParams = FieldParams()) -> PotentialFields:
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
    """
    rep = repulsive_field(labels, coefficients, resolution, k_rep=params.k_rep, decay=params.decay_m,
                          epsilon=params.epsilon)
    rep_s = smooth(rep, params.smoothing_sigma_m, resolution) if params.smoothing_sigma_m > 0 else rep
    att = attractive_field(labels.shape, goal, resolution, params.k_att)
    total = att + rep_s if params.sign == "standard" else rep_s - att
    return PotentialFields(repulsive=rep, repulsive_smoothed=rep_s, attractive=att,
                           total=total.astype(np.float32, copy=False), params=params)
