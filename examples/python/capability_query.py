"""Query a capability map for a batch of flange poses at once.

    python3 capability_query.py [ARM.h5]   (builds a coarse map of the default arm without one)
"""
import sys

import numpy as np

import graspmap

if len(sys.argv) > 1:
    capmap = graspmap.CapabilityMap.load(sys.argv[1])
else:
    capmap = graspmap.CapabilityMap.build(arm="default", voxel=0.2, points=50, rolls=4)
print(f"{capmap.dims} voxels of {capmap.voxel} m, mean SFE {capmap.mean_sfe:.2f}")

rng = np.random.default_rng(1)
quaternions = rng.normal(size=(100000, 4))
quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
poses = np.hstack([rng.uniform(-1.0, 1.0, size=(100000, 3)), quaternions])  # x y z qx qy qz qw
reachable = capmap.reachable(poses)
print(f"{reachable.mean():.1%} of 100,000 random flange poses are reachable")
best = np.unravel_index(np.argmax(capmap.reachability_index), capmap.reachability_index.shape)
print(f"most reachable voxel {best}, index {capmap.reachability_index[best]:.2f}")
