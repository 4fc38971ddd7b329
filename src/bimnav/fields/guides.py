"""The two inadmissible MHA* guides built from a mission's potential fields."""

from __future__ import annotations

import numpy as np

from .potential import PotentialFields


def mha_guides(fields: PotentialFields, start: tuple[int, int], resolution: float,
                   apf_weight: float) -> list[np.ndarray]:
    """The two inadmissible MHA* heuristics of a mission from ``start``, in cells.

    1. the APF itself rescaled so its attractive part is a distance to the goal
       (``U_total / (0.5 k_att)`` = ``D_goal + U_rep / (0.5 k_att)``; with ``k_att = 0`` the
       potential alone);
    2. the distance to the goal + ``apf_weight`` x the (smoothed) repulsive potential: with the
       default weight 6 a more cautious guide than the APF's 2 (at ``k_att = 1``). With equal
       weights the two guides would be one (the search then shares their queue).

    Both measure the distance to the goal as the fields do (``FieldParams.attraction``). A
    danger-weighted walking distance counts cost, not metres, and MHA* lets a guide expand
    only while its keys stay within ``w2`` of the anchor's, so a guide worth more than the
    walk would be shut out exactly on the dangerous floors it should lead round. It is
    therefore scaled so that at the start it equals the length of the walk it prefers
    (``walk_length / goal_distance`` at the start); the order it ranks cells in is unchanged.
    """
    p = fields.params
    d_start = float(fields.goal_distance[start])
    ratio = np.float32(fields.walk_length[start] / d_start if d_start > 0 else 1.0)
    attractive = ratio * fields.attractive
    total = attractive + fields.repulsive_smoothed if p.sign == "standard" else fields.repulsive_smoothed - attractive
    scale = 0.5 * p.k_att if p.k_att > 0 else 1.0
    apf = total / np.float32(scale * resolution)
    mix = (ratio * fields.goal_distance + np.float32(apf_weight) * fields.repulsive_smoothed) / np.float32(resolution)
    return [apf.astype(np.float32), mix.astype(np.float32)]

