"""Floor plans: a storey of a scene cut at the robot's height band and rasterised to a grid."""

from .build import (
                    Band,
                    FloorLayers,
                    band_cut,
                    blocking_geometry,
                    check_door_states,
                    door_passage,
                    door_state,
                    floor_layers,
                    floorplan,
                    layers_grid,
                    layers_metadata,
                    plan_area,
)
from .cspace import clearance_map, configuration_space, mission_cells
from .storey import floor_height, select_storey

__all__ = [
                    "Band",
                    "FloorLayers",
                    "band_cut",
                    "blocking_geometry",
                    "check_door_states",
                    "clearance_map",
                    "configuration_space",
                    "door_passage",
                    "door_state",
                    "floor_height",
                    "floor_layers",
                    "floorplan",
                    "layers_grid",
                    "layers_metadata",
                    "mission_cells",
                    "plan_area",
                    "select_storey",
]
