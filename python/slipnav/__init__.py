"""slipnav from Python: slip-aware planning for wheeled robots over recorded point clouds.

The C++ library's parts, with numpy arrays in and out (docs/python.md):

- ``score`` — the slip index Is of many configurations at once (a dict of arrays in, arrays out);
- ``contact_margin`` — the contact-set margin of any set of point contacts;
- ``read_cloud``, ``write_pcd``, ``segment`` — clouds as (N, 3) arrays, and the perception
  pipeline from a cloud to a ``TerrainMap``;
- ``TerrainMap``, ``Surface``, ``Edge``, ``load_terrain_map``, ``scenes`` — the terrain map;
- ``Evaluator`` — the robot standing at poses on the map; ``Evaluator.costmap`` and
  ``write_costmap_files`` — costmaps as arrays and as map_server files;
- ``plan`` — one planning query;
- ``slipnav.distributed`` — costmaps of large maps and benchmark campaigns on a Dask cluster.

SI units and radians throughout. Bad files and data raise ``DataError`` (a ``ValueError``) with the
message the command-line tool prints; bad arguments raise ``ValueError``.
"""

from ._slipnav import (  # noqa: F401  (named for readers and linters)
    CONTACT_CASES,
    REJECTIONS,
    SLIP_STATUSES,
    Costmap,
    CostmapGrid,
    DataError,
    Edge,
    Evaluator,
    Robot,
    SegmentResult,
    Surface,
    SurfacePair,
    TerrainMap,
    Verdict,
    contact_margin,
    costmap_grid,
    load_robot,
    load_terrain_map,
    plan,
    planner_names,
    read_cloud,
    read_occupancy_bt,
    scenes,
    score,
    segment,
    write_costmap_files,
    write_occupancy_bt,
    write_pcd,
)

__all__ = [
    "CONTACT_CASES", "REJECTIONS", "SLIP_STATUSES", "Costmap", "CostmapGrid", "DataError", "Edge",
    "Evaluator", "Robot", "SegmentResult", "Surface", "SurfacePair", "TerrainMap", "Verdict",
    "contact_margin", "costmap_grid", "load_robot", "load_terrain_map", "plan", "planner_names",
    "read_cloud", "read_occupancy_bt", "scenes", "score", "segment", "write_costmap_files",
    "write_occupancy_bt", "write_pcd",
]
