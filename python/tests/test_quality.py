import json

import numpy as np
import pytest

import graspmap
from conftest import run_cli

RADIUS = 0.04  # the built-in sphere's


def tetrahedron_grasp():
    """Four contacts at the corners of a regular tetrahedron on the sphere: force closure."""
    corners = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]], float)
    return RADIUS * corners / np.linalg.norm(corners, axis=1, keepdims=True)


@pytest.fixture(scope="module")
def sphere():
    return graspmap.builtin_object("sphere")


def random_grasps(mesh, count, fingers, seed):
    rng = np.random.default_rng(seed)
    faces = rng.integers(0, mesh.num_faces, size=(count, fingers))
    return mesh.vertices[mesh.faces[faces]].mean(axis=2)  # face centroids: on the surface


def test_one_grasp(sphere):
    result = graspmap.quality(sphere, tetrahedron_grasp())
    assert set(result) == {"force_closure", "epsilon", "ows"}
    assert result["force_closure"].shape == () and bool(result["force_closure"])
    assert result["epsilon"] > 0 and result["ows"] > 0
    # Two antipodal contacts never span wrench space (quality.hpp): not force closure.
    p = tetrahedron_grasp()[0]
    pair = graspmap.quality(sphere, np.array([p, -p]), metrics=["epsilon", "volume"])
    assert not pair["force_closure"] and pair["epsilon"] == 0 and "volume" in pair
    # Less friction, a lower epsilon.
    assert graspmap.quality(sphere, tetrahedron_grasp(), mu=0.2)["epsilon"] < result["epsilon"]


def test_batch_matches_single_grasps_and_any_thread_count(sphere):
    grasps = random_grasps(sphere, 300, 4, seed=3)
    batch = graspmap.quality(sphere, grasps, threads=2)
    assert batch["force_closure"].shape == (300,) and batch["force_closure"].dtype == bool
    assert 0 < batch["force_closure"].sum() < 300
    single = graspmap.quality(sphere, grasps, threads=1)
    for key in batch:
        np.testing.assert_array_equal(batch[key], single[key])
    for g in (0, 7, 299):
        one = graspmap.quality(sphere, grasps[g])
        for key in batch:
            assert one[key] == batch[key][g]
    empty = graspmap.quality(sphere, np.zeros((0, 4, 3)))
    assert empty["epsilon"].shape == (0,)


def test_same_numbers_as_the_cli(sphere, tmp_path):
    grasps = random_grasps(sphere, 20, 4, seed=5)
    normals = grasps / np.linalg.norm(grasps, axis=2, keepdims=True)  # outward on the sphere
    contacts = tmp_path / "contacts.json"
    contacts.write_text(json.dumps({"grasps": [
        {"points": g.tolist()} for g in grasps] + [
        {"points": g.tolist(), "normals": n.tolist()} for g, n in zip(grasps, normals)]}))
    _, out, _ = run_cli("quality", "--object", "sphere", "--contacts", contacts, "--mu", 0.4,
                        "--metrics", "epsilon,ows,volume")
    lines = [json.loads(line) for line in out.splitlines()]
    metrics = ("epsilon", "ows", "volume")
    without = graspmap.quality(sphere, grasps, mu=0.4, metrics=metrics)
    given = graspmap.quality(sphere, grasps, normals=normals, mu=0.4, metrics=metrics)
    for g, line in enumerate(lines):
        result, index = (without, g) if g < 20 else (given, g - 20)
        assert line["force_closure"] == bool(result["force_closure"][index])
        for key in metrics:
            assert line[key] == result[key][index], (g, key)


def test_bad_points(sphere):
    grasps = random_grasps(sphere, 10, 3, seed=1)
    grasps[6, 2] *= 1.5  # off the surface
    grasps[8, 0] *= 3.0
    with pytest.raises(ValueError, match=r"grasp 6, point 2 is .* m from the surface"):
        graspmap.quality(sphere, grasps, threads=2)  # the first bad grasp, whatever the threads
    with pytest.raises(ValueError, match="k x 3"):
        graspmap.quality(sphere, np.zeros((4, 2)))
    with pytest.raises(ValueError, match="shape of points"):
        graspmap.quality(sphere, tetrahedron_grasp(), normals=np.ones((3, 3)))
    with pytest.raises(ValueError, match="zero length"):
        graspmap.quality(sphere, tetrahedron_grasp(), normals=np.zeros((4, 3)))
    inward = -tetrahedron_grasp() / np.linalg.norm(tetrahedron_grasp(), axis=1, keepdims=True)
    with pytest.raises(ValueError, match="point 0: the normal points into the object"):
        graspmap.quality(sphere, tetrahedron_grasp(), normals=inward)
    with pytest.raises(ValueError):
        graspmap.quality(sphere, tetrahedron_grasp(), mu=-1)
    with pytest.raises(ValueError):
        graspmap.quality(sphere, tetrahedron_grasp(), metrics=["beauty"])
    with pytest.raises(ValueError):
        graspmap.quality(sphere, tetrahedron_grasp(), backend="magic")
