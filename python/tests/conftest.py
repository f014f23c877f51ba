"""Shared fixtures of the Python tests: the graspmap command they compare against."""

import json
import os
import subprocess
import sys

import pytest

# The tests run from CTest, which sets these; run by hand, they default to the build tree.
SOURCE_DIR = os.environ.get(
    "GRASPMAP_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
CLI = os.environ.get("GRASPMAP_CLI", os.path.join(SOURCE_DIR, "build", "bin", "graspmap"))


def run_cli(*args, check=True):
    """Runs the graspmap command; returns (exit status, stdout, stderr)."""
    done = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True, timeout=600)
    if check and done.returncode != 0:
        raise AssertionError(f"graspmap {' '.join(map(str, args))} failed: {done.stderr}")
    return done.returncode, done.stdout, done.stderr


def cli_error(*args):
    """The one-line message the command fails with (without its "graspmap: error: " prefix)."""
    status, _, stderr = run_cli(*args, check=False)
    assert status == 1, stderr
    line = stderr.strip().splitlines()[-1]
    assert line.startswith("graspmap: error: "), line
    return line[len("graspmap: error: "):]


def jsonl(path):
    with open(path) as f:
        return [json.loads(line) for line in f if line.strip()]


def without_seconds(value):
    """A JSON value without its wall times (the only part of planner output that varies)."""
    if isinstance(value, dict):
        return {k: without_seconds(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [without_seconds(v) for v in value]
    return value


@pytest.fixture
def python_env():
    """The environment a child Python needs to import the module under test."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env
