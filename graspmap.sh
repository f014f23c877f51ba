#!/usr/bin/env bash
# graspmap set-up, build, demo and tests on Debian 12. See README.md.
#   ./graspmap.sh demo    install what is missing, build, run the demo on built-in defaults
#   ./graspmap.sh test    install what is missing, build, run the tests (normal and ASan+UBSan)
#   ./graspmap.sh deps | build | bench [planner|table1|table2|sweep ...]
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config ccache
  libeigen3-dev libassimp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev
  libbenchmark-dev libqhull-dev libfcl-dev liburdfdom-dev liborocos-kdl-dev libhdf5-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-venv
  libjs-three chromium libopenmpi-dev openmpi-bin)
JOBS=${GRASPMAP_JOBS:-$(nproc)}
# Let clones of the project in different folders share ccache entries.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1

log() { echo "graspmap.sh: $*" >&2; }
# The demo's short Table 1 (under two minutes on two cores).
DEMO_MAP_GRASPS=${GRASPMAP_DEMO_MAP_GRASPS:-10}
DEMO_GRASPS=${GRASPMAP_DEMO_GRASPS:-5}

deps() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    log "installing ${missing[*]}"
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi
  browser_test_deps
}

# The browser test's driver: puppeteer-core at the version package-lock.json pins (against the
# system Chromium; puppeteer-core downloads no browser). Node comes from Debian when no node is
# installed (a NodeSource node already brings npm; Debian's npm would conflict with it).
browser_test_deps() {
  local dir=tests/browser
  if ! command -v npm >/dev/null; then
    log "installing nodejs and npm"
    local sudo=()
    [ "$(id -u)" -eq 0 ] || sudo=(sudo)
    "${sudo[@]}" apt-get update -qq
    DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends nodejs npm
  fi
  # A copy of the lock file beside the packages says which lock they were installed from.
  if ! cmp -s "$dir/package-lock.json" "$dir/node_modules/.graspmap-installed-lock.json"; then
    log "installing the browser test's npm packages (npm ci in $dir)"
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    cp "$dir/package-lock.json" "$dir/node_modules/.graspmap-installed-lock.json"
  fi
}

configure_and_build() {  # dir, extra cmake args...
  local dir=$1
  shift
  cmake -S . -B "$dir" -G Ninja "$@" >/dev/null
  cmake --build "$dir" -j "$JOBS"
}

build() { configure_and_build build -DCMAKE_BUILD_TYPE=Release; }

run_tests() {  # dir
  (cd "$1" && ctest --output-on-failure -j "$JOBS" --timeout 1500)
}

# The installed package as another project sees it: install the Release build into a fresh
# prefix, build examples/consumer (find_package(graspmap)) against it and run it; it plans five
# grasps on the mug and fails unless it found the shipped data under the prefix.
consumer_test() {
  local root=$PWD/build/consumer-test
  rm -rf "$root"
  log "installing into $root/prefix and building examples/consumer against it"
  cmake --install build --prefix "$root/prefix" >/dev/null
  cmake -S examples/consumer -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$root/prefix" >/dev/null
  cmake --build "$root/build" -j "$JOBS"
  env -u GRASPMAP_DATA_DIR -u GRASPMAP_HANDS_DIR "$root/build/graspmap_consumer" "$root/prefix"
  # The installed Python package, when the build made one: it must find the installed
  # libraries (its RPATH) and the shipped hand under the prefix.
  local site
  site=$(find "$root/prefix" -path '*-packages/graspmap' -type d | head -n 1)
  if [ -d build/python/graspmap ]; then
    [ -n "$site" ] || { log "the Python package was not installed"; return 1; }
    env -u GRASPMAP_DATA_DIR -u GRASPMAP_HANDS_DIR PYTHONPATH="$(dirname "$site")" \
      /usr/bin/python3 -c 'import graspmap
r = graspmap.Planner(graspmap.builtin_object("mug")).plan(count=2, seed=1)
assert len(r.grasps) == 2 and graspmap.__file__.startswith("'"$root/prefix"'"), graspmap.__file__'
  fi
  log "consumer test passed"
}

demo() {
  local cli=build/bin/graspmap
  mkdir -p out
  log "built-in objects and their properties:"
  for name in $($cli object list | tr -d '[]"' | tr ',' ' '); do
    $cli object make "$name" --out "out/$name.ply"
    $cli object info "out/$name.ply"
  done
  log "meshes written to out/*.ply"
  log "planning 5 grasps on the mug with the default hand:"
  $cli plan --object mug --count 5 --seed 1 --out out/mug_grasps.jsonl \
    --stats out/mug_plan_stats.json --export-scene out/mug_grasps_scene.ply
  cat out/mug_plan_stats.json
  log "grasps in out/mug_grasps.jsonl, the hand on the mug in out/mug_grasps_scene.ply"
  # The maps are cached in out/maps: a second demo run only measures the planners.
  local objects=(sphere banana martini mug)
  log "a short Table 1 of the paper (maps of ${DEMO_MAP_GRASPS} grasps, ${DEMO_GRASPS} grasps per planner):"
  $cli bench table1 --objects "${objects[@]}" --map-grasps "$DEMO_MAP_GRASPS" \
    --grasps "$DEMO_GRASPS" --threads "$JOBS" --cache-dir out/maps --out out/table1.json
  local name map attribute
  for name in "${objects[@]}"; do
    map=$(ls -t out/maps/"$name"-*.h5 | head -n 1)  # the newest: this run's parameters
    for attribute in frequency max probability; do
      $cli map export "$map" --object "$name" --attribute "$attribute" \
        --out "out/${name}_map_${attribute}.ply"
    done
  done
  map=$(ls -t out/maps/mug-*.h5 | head -n 1)
  $cli view --object mug --grasps out/mug_grasps.jsonl --map "$map" --stats out/mug_plan_stats.json \
    --out out/mug_view.html
  log "the mug's grasps, grasp map and funnel in out/mug_view.html (open it in a browser)"
  log "Table 1 in out/table1.json, grasp maps in out/maps/, their PLY views (grey: dark = low," \
    "light = high) in out/*_map_{frequency,max,probability}.ply"
}

case "${1:-}" in
  deps) deps ;;
  build) deps; build ;;
  demo) deps; build; demo ;;
  test)
    deps
    build
    run_tests build
    consumer_test
    log "sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer)"
    configure_and_build build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPMAP_SANITIZE=ON \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1"
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 run_tests build-asan
    ;;
  bench)  # no arguments: list the benchmarks; otherwise run `graspmap bench ARGS`
    deps
    build
    shift
    if (($#)); then
      build/bin/graspmap bench "$@"
    else
      ls build/bin/bench_*
      build/bin/graspmap bench --help
    fi
    ;;
  *)
    echo "usage: $0 demo|test|deps|build|bench" >&2
    exit 2
    ;;
esac
