"""slipnav from Python: a cloud to a terrain map, a costmap and a path (docs/python.md).

Run from a build tree:  PYTHONPATH=build/release/python python3 docs/python_example.py
"""

import math
import os
import tempfile

import numpy as np

import slipnav

HERE = os.path.dirname(os.path.abspath(__file__))
CLOUD = os.path.join(HERE, "..", "maps", "data", "scenes", "two-ramp.pcd")

# 1. The slip index of many configurations at once: a robot on one plane pitched 0..20°.
pitch = np.radians(np.linspace(0.0, 20.0, 5))
isg = slipnav.score({"s1_pitch_rad": pitch, "s2_pitch_rad": pitch, "robot_pitch_rad": pitch,
                     "s1_mu_s": 0.6, "s2_mu_s": 0.6})["Isg"]
print("Isg on a plane pitched 0, 5, 10, 15, 20 deg:", np.round(isg, 3))

# 2. A recorded cloud (an (N, 3) array) to the terrain map.
points = slipnav.read_cloud(CLOUD)
seg = slipnav.segment(points)
terrain = seg.map
print(f"{len(points)} points -> {len(terrain.surfaces)} surfaces, {len(terrain.edges)} edges; "
      f"map from {terrain.min_xy.round(2)} to {terrain.max_xy.round(2)} m")
for s in sorted(terrain.surfaces, key=lambda s: -s.area_m2)[:3]:
    print(f"  surface of {s.area_m2:5.1f} m2 inclined {math.degrees(s.inclination_rad):4.1f} deg, mu_s {s.mu_s}")

# 3. The robot standing there, and the costmap as arrays (with body collision on the occupied cells).
ev = slipnav.Evaluator(terrain, occupancy=seg.occupancy, occupancy_resolution_m=seg.occupancy_resolution_m)
cm = ev.costmap(resolution_m=0.1, headings=8)
known = np.isfinite(cm.worst)
print(f"costmap {cm.width} x {cm.height} cells: {known.sum()} with ground, "
      f"{(cm.worst[known] >= ev.threshold).sum()} safe in every heading")
out = tempfile.mkdtemp(prefix="slipnav_costmap_")
slipnav.write_costmap_files(cm, ev.threshold, out)
print("map_server files in", out)

# 4. A path up the gentle ramp.
result = slipnav.plan(ev, (-2.0, -1.5, 0.0), (5.0, -1.5, 0.0), time_s=2.0, seed=1)
assert result["status"] == "found", result["message"]
print(f"path of {result['length_m']:.2f} m, {len(result['path'])} states, smallest Isg {result['min_isg']:.3f}")
