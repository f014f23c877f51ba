"""graspmap: multi-fingered grasp planning with object-specific grasp maps.

A thin layer over the C++ library (the module _graspmap); see docs/PYTHON.md.

    import graspmap
    mesh = graspmap.builtin_object("mug")
    result = graspmap.Planner(mesh, hand="default").plan(count=5, seed=1)
    result.to_jsonl("mug_grasps.jsonl")
"""

from ._graspmap import (
    Arm,
    CapabilityMap,
    Grasp,
    GraspMap,
    Hand,
    Mesh,
    PlanResult,
    Planner,
    __version__,
    builtin_object,
    builtin_object_names,
    data_dir,
    load_mesh,
    quality,
    read_grasps,
)

__all__ = [
    "Arm",
    "CapabilityMap",
    "Grasp",
    "GraspMap",
    "Hand",
    "Mesh",
    "PlanResult",
    "Planner",
    "__version__",
    "builtin_object",
    "builtin_object_names",
    "data_dir",
    "load_mesh",
    "quality",
    "read_grasps",
]
