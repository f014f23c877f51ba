"""Ctrl-C during map builds in a real child process, and saves that fail half-way: either way
no half-written file is left behind."""

import resource
import signal
import subprocess
import sys
import textwrap

import pytest

import graspmap
from conftest import CLI, interrupt_child

# Each child builds something that would take many minutes, prints "building" once the long
# call has started (from its first progress report) and exits 130 on KeyboardInterrupt.
BUILDS = {
    "grasp_map": """
        m = graspmap.GraspMap.build(graspmap.builtin_object("martini"), grasps=1000000, seed=1,
                                    threads=2, progress=started)
        m.save(out)
    """,
    "capability_map": """
        m = graspmap.CapabilityMap.build(voxel=0.03, threads=2, progress=started)
        m.save(out)
    """,
    "learning_plan": """
        graspmap.Planner(graspmap.builtin_object("martini"), map=out, learn=True,
                         checkpoint=1).plan(count=100000, seed=1, threads=2, progress=started)
    """,
}


@pytest.mark.parametrize("build", sorted(BUILDS))
def test_sigint_stops_a_build_within_two_seconds_and_leaves_no_partial_file(
        build, tmp_path, python_env):
    out = tmp_path / "out.h5"
    script = textwrap.dedent("""
        import sys, graspmap
        out = sys.argv[1]
        said = []
        def started(done, count):
            if not said:
                said.append(1)
                print("building", flush=True)
        try:
    """) + textwrap.indent(textwrap.dedent(BUILDS[build]), "    ") + textwrap.dedent("""
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(130)
        sys.exit(0)
    """)
    status, elapsed, rest = interrupt_child(script, [out], python_env, "building")
    assert status == 130 and rest == "interrupted"
    assert elapsed < 2.0, f"{elapsed:.2f} s from SIGINT to exit"
    # Nothing but a complete file: no temporary sibling, and the learning plan's checkpoint (if
    # one was written) is a whole map.
    leftovers = sorted(p.name for p in tmp_path.iterdir() if p.name != "out.h5")
    assert leftovers == []
    if build == "learning_plan":
        if out.exists():
            assert graspmap.GraspMap.load(out).grasps >= 1
    else:
        assert not out.exists()


# A save that fails half-way: the child may write only a few kilobytes per file (RLIMIT_FSIZE;
# SIGXFSZ ignored, so the write fails with EFBIG instead of killing it).
SAVES = {
    "grasp_map": "graspmap.GraspMap.build(graspmap.builtin_object('banana'), grasps=4, seed=3)",
    "capability_map": "graspmap.CapabilityMap.build(voxel=0.2, points=50, threads=1)",
    "grasps": "graspmap.Planner(graspmap.builtin_object('mug')).plan(count=8, seed=1)",
}
SAVE_CALLS = {"grasp_map": "save", "capability_map": "save", "grasps": "to_jsonl"}


@pytest.mark.parametrize("kind", sorted(SAVES))
def test_a_failing_save_leaves_the_old_file_and_nothing_else(kind, tmp_path, python_env):
    out = tmp_path / "out.file"
    out.write_bytes(b"the old contents")
    script = textwrap.dedent(f"""
        import resource, signal, sys, graspmap
        made = {SAVES[kind]}
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))
        try:
            made.{SAVE_CALLS[kind]}(sys.argv[1])
        except OSError as error:
            print("failed:", error, flush=True)
            sys.exit(3)
        sys.exit(0)
    """)
    done = subprocess.run([sys.executable, "-c", script, str(out)], capture_output=True,
                          text=True, env=python_env, timeout=300)
    assert done.returncode == 3, (done.stdout, done.stderr)
    assert done.stdout.startswith("failed: " + str(out)), done.stdout
    assert out.read_bytes() == b"the old contents"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.file"]


def test_a_save_into_a_missing_folder_or_onto_a_folder_fails_cleanly(tmp_path):
    grasp_map = graspmap.GraspMap.build(graspmap.builtin_object("banana"), grasps=2, seed=3)
    with pytest.raises(OSError, match="does not exist"):
        grasp_map.save(tmp_path / "missing" / "map.h5")
    (tmp_path / "folder.h5").mkdir()
    with pytest.raises(OSError, match="is a directory"):
        grasp_map.save(tmp_path / "folder.h5")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["folder.h5"]
    assert list((tmp_path / "folder.h5").iterdir()) == []


def test_the_cli_reports_a_failing_save_in_one_line(tmp_path):
    # The same failure in the command: status 1 and its one-line error, not a crash at exit
    # (HDF5's exit handler used to close the half-closed file again and segfault).
    def limit_file_size():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (2048, 2048))

    out = tmp_path / "arm.h5"
    done = subprocess.run([CLI, "capmap", "build", "--voxel", "0.2", "--points", "50", "--out",
                           str(out)], capture_output=True, text=True, timeout=300,
                          preexec_fn=limit_file_size)
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip() == f"graspmap: error: {out}: cannot flush the HDF5 file (disk full?)"
    assert list(tmp_path.iterdir()) == []
