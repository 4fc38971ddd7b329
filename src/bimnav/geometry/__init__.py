"""Geometry below the readers and the floor plan: band sections of meshes, footprints and their cache, rasterising."""
