import os

import numpy as np
import pytest

import graspmap
from conftest import SOURCE_DIR


def test_hand_fingers_joints_and_limits():
    hand = graspmap.Hand.load("default")
    assert hand.name and len(hand.fingers) >= 3
    assert len(hand.joints) == hand.dof == hand.lower.shape[0] == hand.upper.shape[0]
    assert np.all(hand.lower <= hand.upper)
    with pytest.raises(FileNotFoundError):
        graspmap.Hand.load("/nonexistent/hand.json")


def test_data_dir(monkeypatch, tmp_path):
    # A build tree reads the source tree's data/ (an installed one its prefix's share/graspmap:
    # python.pip_install checks that).
    assert os.path.samefile(graspmap.data_dir(), os.path.join(SOURCE_DIR, "data"))
    monkeypatch.setenv("GRASPMAP_DATA_DIR", str(tmp_path))
    assert graspmap.data_dir() == str(tmp_path)


def test_hand_forward_kinematics():
    hand = graspmap.Hand.load("default")
    middle = (hand.lower + hand.upper) / 2
    poses = hand.forward(middle)
    assert all(p.shape == (4, 4) for p in poses.values())
    by_name = hand.forward(dict(zip(hand.joints, middle)))
    assert poses.keys() == by_name.keys()
    for name in poses:
        np.testing.assert_array_equal(poses[name], by_name[name])
    # Another joint value moves some link; a palm pose moves every link with it.
    moved = hand.forward(np.where(np.arange(hand.dof) == 0, hand.upper, middle))
    assert any(not np.allclose(moved[n], poses[n]) for n in poses)
    shifted = hand.forward(middle, palm_pose=[0.1, 0.2, 0.3, 0, 0, 0, 1])
    for name in poses:
        np.testing.assert_allclose(shifted[name][:3, 3], poses[name][:3, 3] + [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="no finger joint"):
        hand.forward({"elbow": 0.0})
    with pytest.raises(ValueError, match="array of"):
        hand.forward(np.zeros(hand.dof + 1))


def test_arm_fk_and_ik():
    arm = graspmap.Arm("default")
    assert arm.dof == 7 and len(arm.joints) == 7
    q = 0.3 * (arm.lower + arm.upper) / 2 + 0.2
    pose = arm.fk(q)
    assert pose.shape == (4, 4)
    np.testing.assert_allclose(pose[:3, :3] @ pose[:3, :3].T, np.eye(3), atol=1e-12)
    solution = arm.ik(pose)
    assert solution is not None and np.all(solution >= arm.lower) and np.all(solution <= arm.upper)
    np.testing.assert_allclose(arm.fk(solution), pose, atol=1e-6)
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 0.0]
    assert arm.ik(far) is None
    with pytest.raises(ValueError, match="7 joint values"):
        arm.fk(np.zeros(6))
    with pytest.raises(ValueError, match="rigid transform"):
        arm.ik(np.ones((4, 4)))
    with pytest.raises(ValueError, match="base and tip"):
        graspmap.Arm("default", base="torso")
    with pytest.raises(ValueError, match="needs base"):
        graspmap.Arm("/some/arm.urdf")
