"""Floor plans: a storey of a scene cut at the robot's height band and rasterised to a grid."""

from .build import (Band, FloorLayers, band_cut, blocking_geometry, check_door_states, door_passage, door_state, floor_layers,
                    floorplan, layers_grid, layers_metadata, plan_area)
from .cspace import clearance_map, configuration_space, mission_cells
from .storey import floor_height, select_storey

__all__ = ["Band", "FloorLayers", "band_cut", "blocking_geometry", "door_passage", "floor_layers", "layers_grid", "layers_metadata", "check_door_states", "door_state", "plan_area", "floorplan", "clearance_map",
           "configuration_space", "mission_cells", "floor_height", "select_storey"]
