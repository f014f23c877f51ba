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
    keeps ticking every millisecond or so, and counts the ticks made while a call ran: with the
    GIL held by `call` this thread can tick only between two calls (and at a call's very start,
    before the library takes over), never in the middle of one. A loaded machine slows the
    ticking, so the bar is low (5 % of a free thread's rate), but a held GIL gives none at all."""
    calls = []

    def run():
        begin = time.monotonic()
        while not calls or time.monotonic() - begin < 0.5:
            start = time.monotonic()
            call()
            calls.append((start, time.monotonic()))

    thread = threading.Thread(target=run)
    ticks = []
    thread.start()
    while thread.is_alive():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    thread.join()
    margin = 0.005  # the switch interval: a tick just after a call began, before it entered C++
    windows = [(start + margin, end - margin) for start, end in calls if end - start > 2 * margin]
    inside = sum(1 for t in ticks if any(low < t < high for low, high in windows))
    span = sum(high - low for low, high in windows)
    assert span > 0.1, calls  # the calls must be long enough to tell
    assert inside >= max(10, 0.05 * span / 0.001), (inside, span, len(calls))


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
