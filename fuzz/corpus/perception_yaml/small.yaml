gravity:
  up: [0, 0, 1]
voxel_m: 0.05
