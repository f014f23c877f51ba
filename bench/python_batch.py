"""Issue 18's batch goals from Python: quality() on 100,000 grasps against the C++ loop it wraps
(bench_wrench's point_grasp_batch, the same grasps), and CapabilityMap.reachable on 1,000,000
poses. Figures in docs/BENCHMARKS.md.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_batch.py [CAPMAP.h5]
"""
import sys
import time

import numpy as np

import graspmap


def best_of(runs, call):
    """The fastest of `runs` calls: (wall seconds, CPU seconds of the whole process, i.e. of all
    its threads). On a shared machine the CPU time is the steadier figure."""
    times = []
    for _ in range(runs):
        wall, cpu = time.perf_counter(), time.process_time()
        call()
        times.append((time.perf_counter() - wall, time.process_time() - cpu))
    return min(times)


mug = graspmap.builtin_object("mug")
g = np.arange(100000)[:, None]
faces = (g * 7919 + np.arange(4)[None, :] * 104729) % mug.num_faces  # as point_grasp_batch
points = mug.vertices[mug.faces[faces]].mean(axis=2)
for threads in (1, 2):
    seconds, cpu = best_of(3, lambda: graspmap.quality(mug, points, threads=threads))
    print(f"quality/mug/100000/{threads}: {seconds * 1000:.0f} ms wall, {cpu * 1000:.0f} ms CPU "
          f"({1e6 * seconds / len(points):.2f} us per grasp)")

if len(sys.argv) > 1:
    capmap = graspmap.CapabilityMap.load(sys.argv[1])
else:
    capmap = graspmap.CapabilityMap.build(voxel=0.1, threads=2)
rng = np.random.default_rng(1)
q = rng.normal(size=(1000000, 4))
q /= np.linalg.norm(q, axis=1, keepdims=True)
poses = np.hstack([rng.uniform(-0.9, 0.9, size=(1000000, 3)), q])
for threads in (1, 2):
    seconds, cpu = best_of(5, lambda: capmap.reachable(poses, threads=threads))
    print(f"reachable/1000000/{threads}: {seconds * 1000:.1f} ms wall, {cpu * 1000:.1f} ms CPU "
          f"({len(poses) / seconds / 1e6:.1f} million poses per second; "
          f"{len(poses) / cpu / 1e6:.1f} million per CPU second), "
          f"{capmap.reachable(poses).mean():.1%} reachable")
