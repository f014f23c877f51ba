"""Planner(map=..., learn=True, checkpoint=K) and PlanResult.export_scene: the CLI's
`plan --map FILE --learn --checkpoint K` and `plan --export-scene FILE --export-count N`."""

import numpy as np
import pytest

import graspmap
from conftest import cli_error, jsonl, run_cli, without_seconds


@pytest.fixture(scope="module")
def mug():
    return graspmap.builtin_object("mug")


def test_learning_writes_the_map_the_cli_writes(mug, tmp_path):
    python_map, cli_map = tmp_path / "python.h5", tmp_path / "cli.h5"
    planner = graspmap.Planner(mug, map=str(python_map), learn=True, checkpoint=0)
    assert not python_map.exists()  # nothing is written before planning
    result = planner.plan(count=3, seed=5, threads=2)
    result.to_jsonl(tmp_path / "python.jsonl")
    run_cli("plan", "--object", "mug", "--map", cli_map, "--learn", "--checkpoint", 0, "--count",
            3, "--seed", 5, "--threads", 2, "--out", tmp_path / "cli.jsonl")
    assert without_seconds(jsonl(tmp_path / "python.jsonl")) == without_seconds(
        jsonl(tmp_path / "cli.jsonl"))
    learned, expected = graspmap.GraspMap.load(python_map), graspmap.GraspMap.load(cli_map)
    assert learned.grasps == expected.grasps == 3
    assert [run["learning"] for run in learned.runs] == [True]
    assert learned.runs == expected.runs
    np.testing.assert_array_equal(learned.frequency, expected.frequency)
    np.testing.assert_array_equal(learned.candidates, expected.candidates)
    np.testing.assert_array_equal(learned.max_quality, expected.max_quality)

    # The same planner learns again with another seed: the runs add up; the same seed is
    # refused with the CLI's message, the file left as it was.
    planner.plan(count=2, seed=6, threads=2)
    assert [run["seed"] for run in graspmap.GraspMap.load(python_map).runs] == [5, 6]
    before = python_map.read_bytes()
    with pytest.raises(OSError) as error:
        planner.plan(count=2, seed=6)
    assert str(error.value) == cli_error("plan", "--object", "mug", "--map", python_map,
                                         "--learn", "--count", 2, "--seed", 6)
    assert python_map.read_bytes() == before


def test_checkpoints_are_written_while_planning(mug, tmp_path):
    path = tmp_path / "map.h5"
    count = 60
    seen = []

    def watch(found, attempts):
        # Progress is polled every 50 ms, so only a run much longer than that shows the grasps
        # found in between (4 grasps took under 50 ms on an idle machine and the only poll came
        # at the end). Writes are atomic: a checkpoint read here is always a whole map.
        if 0 < found < count and path.exists():
            seen.append((found, graspmap.GraspMap.load(path).grasps))

    graspmap.Planner(mug, map=str(path), learn=True, checkpoint=1).plan(
        count=count, seed=2, threads=1, progress=watch)
    # A checkpoint after each new grasp: a file holding part of the grasps exists before the run
    # ended. (A checkpoint may hold more grasps than the last polled count: the planner reports
    # its count less often than it accepts grasps.)
    assert any(1 <= stored < count for _, stored in seen), seen
    stored = [grasps for _, grasps in seen]
    assert stored == sorted(stored), seen
    assert graspmap.GraspMap.load(path).grasps == count


def test_learning_options_are_checked(mug, tmp_path):
    with pytest.raises(ValueError, match="learn=True needs map="):
        graspmap.Planner(mug, learn=True)
    with pytest.raises(ValueError, match="checkpoint"):
        graspmap.Planner(mug, map=str(tmp_path / "m.h5"), learn=True, checkpoint=-1)
    with pytest.raises(TypeError, match="learning"):
        graspmap.Planner(mug, learning=True)


def test_export_scene_writes_the_cli_scene(mug, tmp_path):
    result = graspmap.Planner(mug).plan(count=3, seed=4, threads=2)
    result.export_scene(tmp_path / "python.ply", export_count=2)
    run_cli("plan", "--object", "mug", "--count", 3, "--seed", 4, "--threads", 2, "--out",
            tmp_path / "grasps.jsonl", "--export-scene", tmp_path / "cli.ply", "--export-count", 2)
    assert (tmp_path / "python.ply").read_bytes() == (tmp_path / "cli.ply").read_bytes()
    result.export_scene(tmp_path / "default.ply")  # export_count 3, as the CLI's default
    assert (tmp_path / "default.ply").stat().st_size > (tmp_path / "python.ply").stat().st_size
    with pytest.raises(OSError, match="does not exist"):
        result.export_scene(tmp_path / "missing" / "scene.ply")
    assert not (tmp_path / "missing").exists()
