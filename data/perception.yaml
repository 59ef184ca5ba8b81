# slipnav perception parameters (slipnav-perception/1). Every key is optional: a missing key keeps
# the default shown here; an unknown key is an error. SI units; angles in degrees (_deg) at this edge
# only. `slipnav segment --print-config` prints the same defaults. See docs/perception.md.
format: slipnav-perception/1
gravity:
  # none (the cloud is levelled, Z up) | auto (RANSAC for the floor) | x,y,z (up in the cloud frame)
  # | rpy:r,p,y (degrees, cloud -> world) | quat:w,x,y,z
  up: none
  auto_max_tilt_deg: 45        # auto: the floor's normal lies within this angle of the cloud's +Z
crop:                          # in the levelled frame [m]; range from the cloud frame's origin
  min_m: [-10000, -10000, -10000]
  max_m: [10000, 10000, 10000]
  max_range_m: 10000
voxel:
  size_m: 0.05                 # every stage works on this grid (moments of the points in each voxel)
  min_points: 1                # voxels with fewer points are outliers
  max_size_m: 0.2              # sparse scans: the voxel doubles (with the neighbourhood) up to this
  coarsen_outlier_fraction: 0.3  # ... while more than this fraction of the voxels are outliers
neighbourhood:
  radius_m: 0.11               # voxels within this distance are neighbours, for every stage
  outlier_min_neighbours: 4    # voxels with fewer occupied neighbours are outliers
growing:
  angle_deg: 5                 # a voxel's normal against the region's running plane
  distance_m: 0.025            # a voxel's centroid against the region's running plane
  seed_max_curvature: 0.02     # lambda0 / (lambda0 + lambda1 + lambda2) of a seed
  grow_max_curvature: 0.05     # rougher voxels join a region but do not grow it
refine:
  iterations: 2                # voxels go to the best-fitting plane nearby, then planes are refitted
  assign_rms_m: 0.025          # ... when their points' RMS distance to it is below this
merge:
  angle_deg: 2                 # touching regions this close in normal ...
  distance_m: 0.03             # ... and in offset are one surface
surfaces:
  min_area_m2: 0.1             # smaller surfaces are dropped (their points stay unsegmented)
  obstacle_slope_deg: 60       # steeper surfaces are obstacles (never under a wheel)
  thin_obstacle_min_voxels: 12 # leftover voxels on one steep plane: a thin obstacle face (a riser); 0: off
  vertical_snap_deg: 10        # faces this close to vertical are reported vertical (walls, risers); 0: off
  rough_max_rms_m: 0.08        # leftover voxels on one plane within this RMS: rough ground (grass, gravel),
                               # its RMS the surface's roughness; 0: off
  rough_min_voxels: 20         # ... at least this many, 26-connected
scan_gaps:                     # a single scan's rings, seen from its sensor (a file's origin, a bag's TF)
  per_range: 0.3               # ground voxels consecutive along a ray, at most this x range apart, are
                               # neighbours across a ring gap: one plane, the gap its ground; 0: off
  max_m: 4.0                   # ... and at most this far apart
  crease_max_deg: 10           # a gap between two ground planes this close in tilt that meet inside it is
                               # ground, each plane's up to where they meet (a road's crown); 0: off
  ramp_max_deg: 10             # ... meeting nowhere inside it, rising away from the sensor: a ramp through
                               # the rings' facing ends, where they lie on one plane tilted at most this
                               # from each ring's; 0: off
  ramp_min_rays: 3             # ... along at least this many rays
boundary:
  simplify_m: 0.04             # Douglas-Peucker tolerance of the boundary polygons
  close_cells: 2               # morphological closing of each surface's cells (bridges ring gaps)
edges:
  min_support: 4               # touching cell pairs needed for an edge
  step_min_height_m: 0.04      # surfaces that do not meet within this are a step
  min_length_m: 0.25           # shorter edges (surfaces touching at a corner) are dropped
friction:
  default_mu_s: 0.6            # mu_s of every surface without a per-point field or a label
octomap:
  resolution_m: 0.05
  min_height_m: 0.05           # points this close above the ground under them are ground, not obstacle
index:
  resolution_m: 0.05           # 2.5D index of the map (coarsened for very wide maps, ~4 M cells at most)
compute:
  threads: 0                   # threads of the per-voxel stages, 0: one per core (the same map for any)
