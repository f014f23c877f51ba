"""Shared fixtures of the Python tests: the graspmap command they compare against."""

import json
import os
import signal
import subprocess
import sys
import threading
import time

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


def assert_releases_the_gil(call):
    """Runs `call` on a thread, again and again for at least half a second, while this thread
    keeps ticking every millisecond or so: with the GIL held by `call`, this thread could only
    tick between two calls, not during one."""
    span = {}

    def run():
        span["start"] = time.monotonic()
        calls = 0
        while calls == 0 or time.monotonic() - span["start"] < 0.5:
            call()
            calls += 1
        span["end"] = time.monotonic()
        span["calls"] = calls

    thread = threading.Thread(target=run)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    thread.join()
    length = span["end"] - span["start"]
    inside = [t for t in ticks if span["start"] + 0.05 < t < span["end"] - 0.05]
    # At least a quarter of the ticks a free thread makes, and many more than the calls' gaps.
    assert len(inside) > max(0.25 * (length - 0.1) / 0.001, 4 * span["calls"]), (
        len(inside), length, span["calls"])


@pytest.fixture
def python_env():
    """The environment a child Python needs to import the module under test."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


def interrupt_child(script, args, env, started):
    """Runs `script` in a child Python, waits for its first line (`started`), lets it work for a
    second and sends SIGINT. Returns (exit status, seconds from SIGINT to exit, the rest of its
    output)."""
    child = subprocess.Popen([sys.executable, "-c", script, *map(str, args)],
                             stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert child.stdout.readline().strip() == started
        time.sleep(1.0)  # well into the long call
        assert child.poll() is None
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        status = child.wait(timeout=20)
        elapsed = time.monotonic() - sent
    finally:
        child.kill()
    return status, elapsed, child.stdout.read().strip()
