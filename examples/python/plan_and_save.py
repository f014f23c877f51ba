"""Plan grasps on a mesh and save them as JSON Lines (the format of `graspmap plan --out`).

    python3 plan_and_save.py [MESH_OR_BUILTIN] [OUT.jsonl]
"""
import sys

import graspmap

source = sys.argv[1] if len(sys.argv) > 1 else "mug"
out = sys.argv[2] if len(sys.argv) > 2 else "grasps.jsonl"

if source in graspmap.builtin_object_names():
    mesh = graspmap.builtin_object(source)
else:
    mesh = graspmap.load_mesh(source, units="m")
planner = graspmap.Planner(mesh, hand="default", mu=0.5)
result = planner.plan(count=5, seed=1, progress=lambda found, attempts: print(
    f"\r{found} grasps in {attempts} attempts", end="", file=sys.stderr))
print(file=sys.stderr)
for grasp in result.grasps:
    print(f"attempt {grasp.attempt}: quality {grasp.quality:.4f}, palm at {grasp.palm_pose[:3]}")
print(f"{result.stats['time_per_grasp_ms']:.1f} ms per grasp")
result.to_jsonl(out)
assert len(graspmap.read_grasps(out)) == len(result.grasps)
print(f"wrote {out}")
