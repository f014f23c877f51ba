import textwrap
import threading

import numpy as np
import pytest

import graspmap
from conftest import (assert_releases_the_gil, cli_error, interrupt_child, jsonl, run_cli,
                      without_seconds)


@pytest.fixture(scope="module")
def mug():
    return graspmap.builtin_object("mug")


@pytest.fixture(scope="module")
def mug_result(mug):
    return graspmap.Planner(mug, hand="default").plan(count=3, seed=4, threads=2)


def test_plan_returns_grasps_and_stats(mug_result):
    hand = graspmap.Hand.load("default")
    assert len(mug_result.grasps) == len(mug_result) == 3 and not mug_result.exhausted
    attempts = [g.attempt for g in mug_result.grasps]
    assert attempts == sorted(attempts)
    for grasp in mug_result.grasps:
        k = len(hand.fingers)
        assert grasp.points.shape == (k, 3) and grasp.normals.shape == (k, 3)
        assert grasp.faces.shape == (k,) and grasp.fingers == hand.fingers
        assert grasp.palm_pose.shape == (7,)
        assert np.linalg.norm(grasp.palm_pose[3:]) == pytest.approx(1.0)
        assert set(hand.joints) <= set(grasp.joints)  # and the coupled joints
        assert grasp.quality > 0 and 0 < grasp.robust_quality <= grasp.quality
        assert grasp.arm_joints is None and grasp.flange_pose is None
        assert grasp.funnel[0]["stage"] and grasp.funnel[-1]["out"] == 1
    stats = mug_result.stats
    assert stats["grasps"] == 3 and stats["attempts"] == mug_result.attempts
    assert stats["mean_quality"] == pytest.approx(np.mean([g.quality for g in mug_result.grasps]))


def test_same_grasps_for_any_thread_count(mug, mug_result):
    one = graspmap.Planner(mug).plan(count=3, seed=4, threads=1)
    for a, b in zip(one.grasps, mug_result.grasps):
        assert a.attempt == b.attempt
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_array_equal(a.palm_pose, b.palm_pose)


@pytest.mark.parametrize("options,cli_options", [
    ({}, []),
    ({"sampler": "uniform", "mu": 0.7, "edges": 6, "robust_samples": 2, "self_collision": False},
     ["--sampler", "uniform", "--mu", 0.7, "--edges", 6, "--robust-samples", 2,
      "--no-self-collision"]),
    # The hand sampler's switches and tuning: the same options reach the same stage.
    ({"joint_space_anchors": True, "fixed_finger_order": True, "anchor_tilt": 0.2,
      "anchor_pilot_quality": 1.0, "roll_bins": 6},
     ["--joint-space-anchors", "--fixed-finger-order", "--anchor-tilt", 0.2,
      "--anchor-pilot-quality", 1.0, "--roll-bins", 6]),
])
def test_same_grasps_as_the_cli(mug, tmp_path, options, cli_options):
    cli_file = tmp_path / "cli.jsonl"
    run_cli("plan", "--object", "mug", "--count", 3, "--seed", 7, "--threads", 2,
            "--out", cli_file, *cli_options)
    result = graspmap.Planner(mug, hand="default", **options).plan(count=3, seed=7, threads=2)
    python_file = tmp_path / "python.jsonl"
    result.to_jsonl(python_file)
    assert without_seconds(jsonl(python_file)) == without_seconds(jsonl(cli_file))
    read = graspmap.read_grasps(cli_file)
    assert len(read) == 3
    for a, b in zip(read, result.grasps):
        np.testing.assert_array_equal(a.points, b.points)
        np.testing.assert_array_equal(a.normals, b.normals)
        np.testing.assert_array_equal(a.faces, b.faces)
        np.testing.assert_array_equal(a.palm_pose, b.palm_pose)
        assert a.joints == b.joints and a.quality == b.quality and a.attempt == b.attempt


def test_hand_sampler_switches_change_the_grasps(mug, mug_result):
    # mug_result: the default options, 3 grasps, seed 4; each switch alone plans other grasps
    # from the same seed.
    for switch, value in (("joint_space_anchors", True), ("fixed_finger_order", True),
                          ("roll_bins", 0)):
        other = graspmap.Planner(mug, **{switch: value}).plan(count=3, seed=4, threads=1)
        assert len(other.grasps) == len(mug_result.grasps)
        assert any(not np.array_equal(a.points, b.points)
                   for a, b in zip(other.grasps, mug_result.grasps)), switch


def test_read_grasps_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        graspmap.read_grasps(tmp_path / "none.jsonl")
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"attempt": 1}\n')
    with pytest.raises(OSError, match=r"bad.jsonl: line 1: no \"points\""):
        graspmap.read_grasps(bad)
    bad.write_text("\n{not json\n")
    with pytest.raises(OSError, match="line 2: malformed JSON"):
        graspmap.read_grasps(bad)


def test_bad_options(mug, tmp_path):
    with pytest.raises(TypeError, match="unexpected keyword argument 'colour'"):
        graspmap.Planner(mug, colour="red")
    with pytest.raises(ValueError, match=r"mu must be a finite number"):
        graspmap.Planner(mug, mu=-1.0)
    with pytest.raises(ValueError, match="edges"):
        graspmap.Planner(mug, edges=2)
    with pytest.raises(ValueError):
        graspmap.Planner(mug, sampler="clever")
    with pytest.raises(TypeError):
        graspmap.Planner(mug, starts="many")
    with pytest.raises(ValueError, match="object_pose"):
        graspmap.Planner(mug, arm="default")
    with pytest.raises(ValueError, match="count"):
        graspmap.Planner(mug).plan(count=0)
    missing = tmp_path / "missing_hand.json"
    with pytest.raises(FileNotFoundError) as error:
        graspmap.Planner(mug, hand=str(missing))
    assert str(error.value) == cli_error("plan", "--object", "mug", "--hand", missing)
    with pytest.raises(FileNotFoundError) as error:
        graspmap.Planner(mug, map=str(tmp_path / "missing.h5"))
    assert str(error.value) == cli_error("plan", "--object", "mug", "--map",
                                         tmp_path / "missing.h5")


def test_progress_is_reported_on_the_calling_thread(mug):
    calls = []
    caller = threading.get_ident()

    def progress(found, attempts):
        calls.append((found, attempts, threading.get_ident()))

    graspmap.Planner(mug).plan(count=4, seed=2, progress=progress)
    assert calls and calls[-1][0] == 4
    assert all(thread == caller for _, _, thread in calls)
    assert [c[1] for c in calls] == sorted(c[1] for c in calls)
    with pytest.raises(TypeError):
        graspmap.Planner(mug).plan(count=1, progress=3)
    # An exception in the callback stops the planner and reaches the caller.

    def fail(found, attempts):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        graspmap.Planner(mug).plan(count=50, seed=2, progress=fail)


def test_planning_releases_the_gil():
    planner = graspmap.Planner(graspmap.builtin_object("martini"))
    assert_releases_the_gil(lambda: planner.plan(count=5, seed=1, threads=1))


def test_keyboard_interrupt_stops_planning_within_two_seconds(python_env):
    status, elapsed, rest = interrupt_child(textwrap.dedent("""
        import sys, graspmap
        planner = graspmap.Planner(graspmap.builtin_object("martini"))
        print("planning", flush=True)
        try:
            planner.plan(count=100000, seed=1, threads=2)
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
        sys.exit(0)
    """), [], python_env, "planning")
    assert status == 130 and rest == "interrupted"
    assert elapsed < 2.0, f"{elapsed:.2f} s from SIGINT to exit"


def test_plan_on_an_arm(mug):
    planner = graspmap.Planner(mug, arm="default", object_pose=[0.6, 0.0, 0.3, 0, 0, 0, 1])
    result = planner.plan(count=1, seed=1, threads=2)
    grasp = result.grasps[0]
    arm = graspmap.Arm("default")
    assert set(grasp.arm_joints) == set(arm.joints)
    flange = arm.fk([grasp.arm_joints[name] for name in arm.joints])
    np.testing.assert_allclose(flange[:3, 3], grasp.flange_pose[:3], atol=1e-9)
