import json
import os
import time

import numpy as np
import pytest

import graspmap
from conftest import (SOURCE_DIR, assert_releases_the_gil, cli_error, jsonl, run_cli,
                      without_seconds)


@pytest.fixture(scope="module")
def banana():
    return graspmap.builtin_object("banana")


@pytest.fixture(scope="module")
def banana_map(banana):
    return graspmap.GraspMap.build(banana, grasps=6, seed=3, threads=2)


def test_grasp_map_statistics(banana, banana_map):
    m = banana_map
    assert m.num_faces == banana.num_faces and m.grasps == 6
    assert m.runs == [{"seed": 3, "attempts": m.attempts, "grasps": 6, "learning": False}]
    fingers = len(graspmap.Hand.load("default").fingers)
    # Each grasp counts once on every face it touches (one to `fingers` faces).
    assert 6 <= m.frequency.sum() <= 6 * fingers
    touched = m.frequency > 0
    # The mean is kept in fixed point, within 2^-33 of the exact mean (grasp_map.hpp).
    assert np.all(m.min_quality[touched] <= m.mean_quality[touched] + 1e-9)
    assert np.all(m.mean_quality[touched] <= m.max_quality[touched] + 1e-9)
    assert np.all(m.max_quality[touched] > 0) and np.all(m.frequency[~touched] == 0)
    assert np.all(m.candidates >= m.frequency)
    p = m.probabilities()
    assert p.shape == (banana.num_faces,) and p.sum() == pytest.approx(1.0)
    assert p[touched].mean() > p[~touched].mean()
    assert not np.allclose(m.probabilities(theta_frequency=0.0, theta_quality=0.0,
                                           theta_mean=0.0), p)
    with pytest.raises(ValueError, match="floor"):
        m.probabilities(floor=2.0)
    # The support bound: without the floor the distribution is concentrated on a few faces, and
    # tempered until its perplexity is that share of the faces with grasps.
    def perplexity(q):
        q = q[q > 0]
        return np.exp(-(q * np.log(q)).sum())
    paper = m.probabilities(floor=0.0, min_perplexity=0.0, min_support_perplexity=0.0)
    assert perplexity(paper) < 0.5 * touched.sum()
    bounded = m.probabilities(floor=0.0, min_perplexity=0.0, min_support_perplexity=1.0)
    assert perplexity(bounded) == pytest.approx(touched.sum(), rel=1e-6)
    with pytest.raises(ValueError, match="min_support_perplexity"):
        m.probabilities(min_support_perplexity=1.5)


def test_grasp_map_files_and_the_cli(banana, banana_map, tmp_path):
    path = tmp_path / "banana.h5"
    banana_map.save(path)
    loaded = graspmap.GraspMap.load(path, mesh=banana)
    np.testing.assert_array_equal(loaded.frequency, banana_map.frequency)
    np.testing.assert_array_equal(loaded.max_quality, banana_map.max_quality)
    with pytest.raises(ValueError, match="mesh="):
        graspmap.GraspMap.load(path).probabilities()
    with pytest.raises(OSError, match="built for a mesh of"):
        graspmap.GraspMap.load(path, mesh=graspmap.builtin_object("mug"))
    # The upgrade of a current file (older ones: tests/grasp_map) keeps the map and its version.
    assert graspmap.GraspMap.upgrade(path, tmp_path / "upgraded.h5") == 5
    upgraded = graspmap.GraspMap.load(tmp_path / "upgraded.h5", mesh=banana)
    np.testing.assert_array_equal(upgraded.frequency, banana_map.frequency)
    # The CLI's map build gives the same map for the same seed and options.
    cli_map = tmp_path / "cli.h5"
    run_cli("map", "build", "--object", "banana", "--grasps", 6, "--seed", 3, "--threads", 2,
            "--out", cli_map)
    from_cli = graspmap.GraspMap.load(cli_map, mesh=banana)
    np.testing.assert_array_equal(from_cli.frequency, banana_map.frequency)
    np.testing.assert_array_equal(from_cli.candidates, banana_map.candidates)
    np.testing.assert_array_equal(from_cli.mean_quality, banana_map.mean_quality)
    # A planner on the map finds grasps (the map matches its hand and set-up: uniform sampler).
    result = graspmap.Planner(banana, sampler="uniform", map=str(path)).plan(count=1, seed=5)
    assert len(result.grasps) == 1
    with pytest.raises(OSError, match="banana.h5"):
        graspmap.Planner(banana, mu=0.9, map=str(path))


@pytest.fixture(scope="module")
def capmap():
    return graspmap.CapabilityMap.build(voxel=0.2, points=50, rolls=4, threads=2)


def random_poses(count, seed):
    rng = np.random.default_rng(seed)
    q = rng.normal(size=(count, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    return np.hstack([rng.uniform(-1.2, 1.2, size=(count, 3)), q])


def matrices(poses):
    x, y, z, w = poses[:, 3], poses[:, 4], poses[:, 5], poses[:, 6]
    m = np.zeros((len(poses), 4, 4))
    m[:, 0, 0] = 1 - 2 * (y * y + z * z)
    m[:, 0, 1] = 2 * (x * y - z * w)
    m[:, 0, 2] = 2 * (x * z + y * w)
    m[:, 1, 0] = 2 * (x * y + z * w)
    m[:, 1, 1] = 1 - 2 * (x * x + z * z)
    m[:, 1, 2] = 2 * (y * z - x * w)
    m[:, 2, 0] = 2 * (x * z - y * w)
    m[:, 2, 1] = 2 * (y * z + x * w)
    m[:, 2, 2] = 1 - 2 * (x * x + y * y)
    m[:, :3, 3] = poses[:, :3]
    m[:, 3, 3] = 1
    return m


def test_capability_map_queries(capmap, tmp_path):
    assert capmap.reachability_index.shape == tuple(capmap.dims)
    assert capmap.shapes.shape == tuple(capmap.dims)
    # Percent of the sphere points reachable.
    assert capmap.reachability_index.min() == 0 and 50 < capmap.reachability_index.max() <= 100
    assert capmap.shape_names[0] == "empty" and capmap.shapes.max() < len(capmap.shape_names)
    poses = random_poses(2000, seed=1)
    answers = capmap.reachable(poses)
    assert answers.shape == (2000,) and answers.dtype == bool and 0 < answers.sum() < 2000
    np.testing.assert_array_equal(capmap.reachable(matrices(poses)), answers)
    np.testing.assert_array_equal(capmap.reachable(poses, threads=1), answers)
    # The CLI's capmap query agrees, pose by pose.
    path = tmp_path / "arm.h5"
    capmap.save(path)
    for i in range(8):
        _, out, _ = run_cli("capmap", "query", path, "--pose", *poses[i])
        assert json.loads(out)["reachable"] == bool(answers[i]) == bool(capmap.reachable(poses[i]))
    loaded = graspmap.CapabilityMap.load(path)
    np.testing.assert_array_equal(loaded.reachable(poses), answers)
    with pytest.raises(ValueError, match="n x 7"):
        capmap.reachable(np.zeros((3, 5)))
    assert not capmap.reachable(np.array([0, 0, 0.5, 0, 0, 0, 0.0]))  # no rotation: no pose


def test_map_builds_release_the_gil(banana):
    assert_releases_the_gil(lambda: graspmap.GraspMap.build(banana, grasps=6, seed=9, threads=1))
    assert_releases_the_gil(lambda: graspmap.CapabilityMap.build(voxel=0.2, points=50, threads=1))


def test_long_builds_stop_when_the_progress_callback_raises(banana):
    # The path Ctrl-C takes too: the callback's exception sets the stop flag the library polls.
    def fail(done, count):
        raise RuntimeError("stop here")

    for build in (lambda: graspmap.GraspMap.build(banana, grasps=1000000, progress=fail),
                  lambda: graspmap.CapabilityMap.build(voxel=0.03, progress=fail)):
        start = time.monotonic()
        with pytest.raises(RuntimeError, match="stop here"):
            build()
        # Either build would take many minutes to the end.
        assert time.monotonic() - start < 10


def test_planning_on_an_arm_with_a_capability_map_matches_the_cli(capmap, tmp_path):
    path = tmp_path / "arm.h5"
    capmap.save(path)
    pose = [0.6, 0.0, 0.3, 0, 0, 0, 1]
    result = graspmap.Planner(graspmap.builtin_object("mug"), arm="default", capmap=str(path),
                              object_pose=pose).plan(count=2, seed=3, threads=2)
    stages = [stage["stage"] for stage in result.stats["funnel"]]
    assert "prefilter_reach" in stages and "arm_ik" in stages
    assert all(g.arm_joints is not None and g.flange_pose is not None for g in result.grasps)
    python_file, cli_file = tmp_path / "python.jsonl", tmp_path / "cli.jsonl"
    result.to_jsonl(python_file)
    run_cli("plan", "--object", "mug", "--arm", "default", "--capmap", path, "--object-pose",
            *pose, "--count", 2, "--seed", 3, "--threads", 2, "--out", cli_file)
    assert without_seconds(jsonl(python_file)) == without_seconds(jsonl(cli_file))
    # A map of another arm (the same URDF's chain without its last joint) is refused, with the
    # CLI's message.
    urdf = os.path.join(SOURCE_DIR, "data", "arms", "iiwa14.urdf")
    with pytest.raises(OSError) as error:
        graspmap.Planner(graspmap.builtin_object("mug"), arm=urdf, base="base_link", tip="link_6",
                         capmap=str(path), object_pose=pose)
    assert str(error.value) == cli_error("plan", "--object", "mug", "--arm", urdf, "--base",
                                         "base_link", "--tip", "link_6", "--capmap", path,
                                         "--object-pose", *pose)
