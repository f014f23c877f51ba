import numpy as np
import pytest

import graspmap
from conftest import cli_error


def unit_cube():
    vertices = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    faces = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                      [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    return vertices, faces


def test_builtin_object_properties():
    mug = graspmap.builtin_object("mug")
    assert "mug" in graspmap.builtin_object_names()
    assert mug.vertices.shape == (mug.num_vertices, 3) and mug.vertices.dtype == np.float64
    assert mug.faces.shape == (mug.num_faces, 3) and mug.faces.max() == mug.num_vertices - 1
    assert mug.closed and mug.volume > 0
    # The mug is 9.5 cm tall and 8 cm wide (builtin_objects.hpp).
    extent = mug.bounds[1] - mug.bounds[0]
    assert extent[2] == pytest.approx(0.095, abs=1e-6)
    np.testing.assert_allclose(np.linalg.norm(mug.normals, axis=1), 1.0, atol=1e-12)
    assert mug.areas.sum() == pytest.approx(mug.total_area, rel=1e-12)
    assert mug.rho == pytest.approx(np.linalg.norm(mug.vertices - mug.center, axis=1).max())
    assert "handle" in mug.part_names
    assert mug.face_parts.shape == (mug.num_faces,)
    assert set(np.unique(mug.face_parts)) == set(range(len(mug.part_names)))


def test_views_share_memory_are_read_only_and_keep_the_mesh_alive():
    mesh = graspmap.builtin_object("banana")
    first, second = mesh.vertices, mesh.vertices
    assert np.shares_memory(first, second)  # both view the library's array: no copy
    assert not first.flags.writeable
    with pytest.raises(ValueError):
        first[0, 0] = 1.0
    for name in ("faces", "normals", "areas", "face_parts"):
        a, b = getattr(mesh, name), getattr(mesh, name)
        assert np.shares_memory(a, b) and not a.flags.writeable, name
    expected = np.array(first)
    del mesh, second
    np.testing.assert_array_equal(first, expected)  # the view holds the mesh


def test_mesh_from_arrays_matches_the_builtin_and_is_cleaned():
    mug = graspmap.builtin_object("mug")
    copy = graspmap.Mesh(np.array(mug.vertices), np.array(mug.faces, dtype=np.int64))
    assert copy.content_hash == mug.content_hash
    vertices, faces = unit_cube()
    cube = graspmap.Mesh(vertices, faces)
    assert cube.volume == pytest.approx(1.0) and cube.closed
    np.testing.assert_allclose(cube.center, [0.5, 0.5, 0.5])
    # STL-like input, every triangle with its own corners: merged back to 8 vertices.
    soup = graspmap.Mesh(vertices[faces].reshape(-1, 3), np.arange(36).reshape(12, 3))
    assert soup.num_vertices == 8 and soup.num_faces == 12 and soup.closed
    # A degenerate face is dropped.
    assert graspmap.Mesh(vertices, np.vstack([faces, [[0, 0, 1]]])).num_faces == 12


def test_bad_arrays_are_value_errors():
    vertices, faces = unit_cube()
    with pytest.raises(ValueError, match="n x 3"):
        graspmap.Mesh(vertices[:, :2], faces)
    with pytest.raises(ValueError, match="integer"):
        graspmap.Mesh(vertices, faces.astype(float))
    with pytest.raises(ValueError, match=r"faces\[0\]\[1\] = 8 is not a vertex index"):
        graspmap.Mesh(vertices, np.vstack([[[0, 8, 1]], faces]))
    with pytest.raises(ValueError, match="is not a vertex index"):
        graspmap.Mesh(vertices, -faces)
    bad = vertices.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError):
        graspmap.Mesh(bad, faces)


def test_load_mesh_units_and_scale(tmp_path):
    mesh = graspmap.builtin_object("sphere")
    path = tmp_path / "sphere.ply"
    mesh.save(path)
    in_metres = graspmap.load_mesh(path)
    np.testing.assert_allclose(in_metres.vertices, mesh.vertices, atol=1e-6)
    in_cm = graspmap.load_mesh(str(path), units="cm")
    np.testing.assert_allclose(in_cm.vertices, 0.01 * in_metres.vertices, rtol=1e-12)
    scaled = graspmap.load_mesh(path, scale=2.0)
    assert scaled.volume == pytest.approx(8 * in_metres.volume)
    with pytest.raises(ValueError, match="either units or scale"):
        graspmap.load_mesh(path, units="cm", scale=2.0)
    with pytest.raises(ValueError):
        graspmap.load_mesh(path, units="furlong")


def test_errors_carry_the_cli_messages(tmp_path):
    missing = tmp_path / "missing.obj"
    with pytest.raises(FileNotFoundError) as error:
        graspmap.load_mesh(missing)
    assert str(error.value) == cli_error("object", "info", missing)
    garbage = tmp_path / "garbage.obj"
    garbage.write_bytes(b"\x00\x01 not a mesh\n")
    with pytest.raises(OSError) as error:
        graspmap.load_mesh(garbage)
    assert not isinstance(error.value, FileNotFoundError)
    assert str(error.value) == cli_error("object", "info", garbage)
    # (The CLI checks built-in names with its option parser, so its words differ here.)
    with pytest.raises(ValueError, match="unknown built-in object 'teapot'"):
        graspmap.builtin_object("teapot")
