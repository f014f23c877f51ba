"""Every script of examples/python runs as written."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")


def run(script, tmp_path, env, *args):
    done = subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_every_example_is_tested():
    tested = {"plan_and_save.py", "contact_quality.py", "grasp_map_plot.py",
              "capability_query.py"}
    assert set(f for f in os.listdir(EXAMPLES) if f.endswith(".py")) == tested


def test_plan_and_save(tmp_path, python_env):
    out = run("plan_and_save.py", tmp_path, python_env, "mug", "mug.jsonl")
    assert "wrote mug.jsonl" in out
    with open(tmp_path / "mug.jsonl") as f:
        assert len(f.readlines()) == 5


def test_contact_quality(tmp_path, python_env):
    out = run("contact_quality.py", tmp_path, python_env)
    assert "tetrahedron: force closure True" in out


def test_grasp_map_plot(tmp_path, python_env):
    run("grasp_map_plot.py", tmp_path, python_env, "map.png")
    assert (tmp_path / "map.png").stat().st_size > 1000
    assert (tmp_path / "banana_map.h5").exists()


def test_capability_query(tmp_path, python_env):
    out = run("capability_query.py", tmp_path, python_env)
    assert "of 100,000 random flange poses are reachable" in out
