"""Quality of given contacts: one grasp, then a batch of random ones in parallel.

    python3 contact_quality.py
"""
import numpy as np

import graspmap

sphere = graspmap.builtin_object("sphere")  # radius 4 cm

# Four contacts at the corners of a regular tetrahedron: force closure.
corners = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
points = 0.04 * corners / np.linalg.norm(corners, axis=1, keepdims=True)
one = graspmap.quality(sphere, points, mu=0.5, metrics=("epsilon", "ows"))
print(f"tetrahedron: force closure {bool(one['force_closure'])}, epsilon {float(one['epsilon']):.4f}")

# 10,000 random 3-contact grasps on face centroids: g x k x 3 at once.
rng = np.random.default_rng(1)
faces = rng.integers(0, sphere.num_faces, size=(10000, 3))
grasps = sphere.vertices[sphere.faces[faces]].mean(axis=2)
batch = graspmap.quality(sphere, grasps, metrics=("epsilon",))
closure = batch["force_closure"]
print(f"{closure.mean():.1%} of random 3-contact grasps are force closure, "
      f"best epsilon {batch['epsilon'].max():.4f}")
