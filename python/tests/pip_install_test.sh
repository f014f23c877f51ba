#!/usr/bin/env bash
# CTest python.pip_install (label python, Release build): the pip package as a user installs it
# against an installed graspmap (setup.py's GRASPMAP_PREFIX mode, docs/PYTHON.md). It installs
# the build tree into a fresh prefix, makes a virtual environment with Debian's python3
# (--system-site-packages: its numpy, setuptools and wheel), runs
# `GRASPMAP_PREFIX=prefix pip install --no-build-isolation --no-index .` (only the extension is
# compiled; any network access fails) and then, from a folder outside the source and build trees
# with PYTHONPATH unset, imports graspmap from the environment, checks that the libraries and the
# shipped data it uses are the prefix's, plans on the mug and compares the grasps with the CLI's,
# and loads the Allegro hand by name. Any failing step fails the test; it is skipped (77) only
# when python3-venv is missing and CI is not set.
# Usage: pip_install_test.sh SOURCE_DIR BUILD_DIR GRASPMAP_CLI
set -euo pipefail
source_dir=$(realpath "$1")
build_dir=$(realpath "$2")
cli=$3
python=/usr/bin/python3
say() { echo "pip install test ($SECONDS s): $*"; }

if ! "$python" -c 'import ensurepip' 2>/dev/null; then
  say "$python cannot make a virtual environment with pip: python3-venv is missing"
  [ -z "${CI:-}" ] || { say "failed: CI is set (./graspmap.sh deps installs python3-venv)"; exit 1; }
  say "skipped"
  exit 77
fi

# A fixed folder, emptied on every run: the prefix's paths are in the extension's compile
# commands, so ccache only hits with the same ones. The script itself runs in a folder of its own.
root=$build_dir/python-pip-test
prefix=$root/prefix
venv=$root/venv
rm -rf "$root"
mkdir -p "$root"
run=$(mktemp -d)
trap 'rm -rf "$run"' EXIT
case "$run/" in
  "$source_dir"/* | "$build_dir"/*) say "the temporary folder $run is inside the trees"; exit 1 ;;
esac

# Print a step's log only when the step fails.
logged() {  # log, command...
  local log=$1
  shift
  "$@" >"$log" 2>&1 || { cat "$log"; say "failed: $*"; exit 1; }
}

say "installing the build tree into $prefix"
logged "$root/install.log" cmake --install "$build_dir" --prefix "$prefix"

# The installed allegro.json names its URDF by a path relative to itself, which leads to
# PREFIX/shared/data/...: the third-party data goes there (docs/ARCHITECTURE.md, hand).
shared=${GRASPMAP_SHARED_DATA:-$(dirname "$source_dir")/shared/data}
allegro=$shared/hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf
if [ -f "$allegro" ]; then
  mkdir -p "$prefix/shared"
  ln -s "$(realpath "$shared")" "$prefix/shared/data"
  load_allegro=yes
elif [ -n "${CI:-}" ]; then
  say "CI is set but the shared data file is missing: $allegro"
  exit 1
else
  say "not loading the Allegro hand: its URDF $allegro is missing (GRASPMAP_SHARED_DATA)"
  load_allegro=no
fi

say "making a virtual environment in $venv"
logged "$root/venv.log" "$python" -m venv --system-site-packages "$venv"

say "pip install with GRASPMAP_PREFIX=$prefix (log: $root/pip.log)"
# --isolated: no pip configuration from the environment (this machine sets PIP_FIND_LINKS); a
# proxy nobody listens on: pip must need no network.
(cd "$source_dir" && logged "$root/pip.log" env -u PYTHONPATH GRASPMAP_PREFIX="$prefix" \
  http_proxy=http://127.0.0.1:9 https_proxy=http://127.0.0.1:9 \
  "$venv/bin/pip" --isolated --disable-pip-version-check install -v \
  --no-build-isolation --no-index .)

say "planning with the CLI and, from $run, with the installed package"
"$cli" plan --object mug --count 3 --seed 1 --threads 1 --out "$run/cli.jsonl" >/dev/null
cd "$run"
env -u PYTHONPATH -u LD_LIBRARY_PATH -u GRASPMAP_DATA_DIR -u GRASPMAP_HANDS_DIR \
  "$venv/bin/python" - "$venv" "$prefix" "$load_allegro" "$source_dir/python/tests/conftest.py" <<'EOF'
import importlib.util
import os
import sys

import graspmap

venv, prefix, load_allegro, conftest = sys.argv[1:]


def inside(path, folder):
    return os.path.realpath(path).startswith(os.path.realpath(folder) + os.sep)


assert inside(graspmap.__file__, venv), graspmap.__file__
assert inside(graspmap._graspmap.__file__, venv), graspmap._graspmap.__file__
# The extension's RPATH: the libraries loaded are the prefix's; they read its shipped data.
with open("/proc/self/maps") as maps:
    libraries = {line.split()[-1] for line in maps if "/libgraspmap_" in line}
assert libraries and all(inside(lib, prefix) for lib in libraries), libraries
assert inside(graspmap.data_dir(), prefix), graspmap.data_dir()


# The pytest suite's helpers, loaded by path (the tests' folder stays off sys.path).
spec = importlib.util.spec_from_file_location("conftest", conftest)
helpers = importlib.util.module_from_spec(spec)
spec.loader.exec_module(helpers)


def grasps(path):
    return helpers.without_seconds(helpers.jsonl(path))


result = graspmap.Planner(graspmap.builtin_object("mug")).plan(count=3, seed=1, threads=1)
result.to_jsonl("venv.jsonl")
assert len(grasps("cli.jsonl")) == 3, grasps("cli.jsonl")
assert grasps("venv.jsonl") == grasps("cli.jsonl"), "the installed package planned other grasps"
if load_allegro == "yes":
    hand = graspmap.Hand.load("allegro")
    assert hand.name == "allegro" and len(hand.fingers) == 4, (hand.name, hand.fingers)
print(f"graspmap {graspmap.__version__} from {os.path.dirname(graspmap.__file__)}: "
      f"3 grasps as the CLI's, data in {graspmap.data_dir()}")
EOF
say "passed"
