#!/usr/bin/env bash
# graspmap set-up, build, demo and tests on Debian 12. See README.md.
#   ./graspmap.sh demo    install what is missing, build, run the demo on built-in defaults
#   ./graspmap.sh test    install what is missing, build, run the tests (normal and ASan+UBSan)
#   ./graspmap.sh deps | build | bench [planner|table1|table2|sweep ...]
#   ./graspmap.sh fuzz [TARGET|all] [SECONDS]   libFuzzer campaign (build-fuzz/, tests/fuzz/)
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config ccache
  libeigen3-dev libassimp-dev nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev
  libbenchmark-dev libqhull-dev libfcl-dev liburdfdom-dev liborocos-kdl-dev libhdf5-dev libmeshoptimizer-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib python3-venv python3-wheel
  libjs-three chromium libopenmpi-dev openmpi-bin clang libclang-rt-14-dev)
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


# The libFuzzer campaign (tests/fuzz): clang with ASan+UBSan in build-fuzz/, only the library,
# the CLI's commands and the harnesses (no tests, benchmarks or Python). Every target runs
# SECONDS (default 60) on its corpus (build-fuzz/corpus/TARGET, kept between runs), the
# generated seeds, the shipped and shared data and tests/fuzz/regressions/TARGET; a crash, a leak,
# an input running over 10 s or allocating over 2 GB fails the campaign (except in a target with
# a known open finding, tests/fuzz/open/TARGET) and is saved under build-fuzz/findings/TARGET/. Figures of each run go to build-fuzz/fuzz-summary.tsv.
FUZZ_TARGETS=(mesh_obj mesh_stl mesh_ply mesh_off mesh_gltf mesh_glb urdf hand grasp_map_file
  grasp_map_sealed capability_map capability_map_sealed contacts grasps_jsonl cli_options)

fuzz_seed_dirs() {  # target: the seed folders of its corpus (besides build-fuzz/seeds/TARGET)
  local shared=../shared/data
  case "$1" in
    mesh_obj) echo "$shared/objects/ycb_011_banana/collision.obj $shared/objects/pybullet_toys/bunny.obj" ;;
    mesh_stl) echo "$shared/arms/example-robot-data/robots/panda_description/meshes/collision/finger.stl" \
      "$shared/arms/example-robot-data/robots/panda_description/meshes/collision/hand.stl" \
      "$shared/arms/iiwa14/kuka_lbr_iiwa_support/meshes/lbr_iiwa_14_r820/collision/link_7.stl" ;;
    urdf) echo "data/arms/iiwa14.urdf data/hands/default/hand.urdf" \
      "$shared/arms/example-robot-data/robots/panda_description/urdf/panda.urdf" \
      "$shared/arms/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf" \
      "$shared/hands/allegro/allegro_hand_description/allegro_hand_description_right.urdf" ;;
    hand) echo "data/hands/default/hand.json data/hands/allegro.json" ;;
  esac
}

fuzz_options() {  # target: its dictionary and input length
  local dicts=tests/fuzz/dictionaries
  case "$1" in
    mesh_obj) echo "-dict=$dicts/obj.dict -max_len=65536" ;;
    mesh_stl) echo "-dict=$dicts/stl.dict -max_len=65536" ;;
    mesh_ply) echo "-dict=$dicts/ply.dict -max_len=65536" ;;
    mesh_off) echo "-dict=$dicts/off.dict -max_len=16384" ;;
    mesh_gltf | mesh_glb | hand | contacts | grasps_jsonl) echo "-dict=$dicts/json.dict -max_len=16384" ;;
    urdf) echo "-dict=$dicts/urdf.dict -max_len=16384" ;;
    grasp_map_file | grasp_map_sealed | capability_map | capability_map_sealed)
      echo "-max_len=131072" ;;
    cli_options) echo "-dict=build-fuzz/seeds/cli_options.dict -max_len=1024" ;;
  esac
}

fuzz_asan_options() {  # target: its ASAN_OPTIONS
  case "$1" in
    # Whole allocation stacks (slower), so that the suppression of an HDF5-internal leak
    # (tests/fuzz/fuzz_targets.cpp, docs/RELIABILITY.md) matches its frame inside libhdf5.
    grasp_map_file | grasp_map_sealed | capability_map | capability_map_sealed)
      echo "detect_leaks=1:allocator_may_return_null=1:fast_unwind_on_malloc=0" ;;
    *) echo "detect_leaks=1:allocator_may_return_null=1" ;;
  esac
}

fuzz() {  # [TARGET|all] [SECONDS]
  local only=${1:-all} seconds=${2:-60} target failed=()
  if [ "$only" != all ] && [[ ! " ${FUZZ_TARGETS[*]} " =~ " $only " ]]; then
    log "unknown fuzz target '$only' (targets: ${FUZZ_TARGETS[*]})"
    return 2
  fi
  CC=clang CXX=clang++ configure_and_build build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DGRASPMAP_FUZZ=ON -DGRASPMAP_BUILD_TESTS=OFF \
    -DGRASPMAP_BUILD_BENCHMARKS=OFF -DGRASPMAP_PYTHON=OFF -DGRASPMAP_INSTALL=OFF
  rm -rf build-fuzz/seeds
  build-fuzz/bin/fuzz_seeds build-fuzz/seeds
  mkdir -p build-fuzz/tmp
  [ -f build-fuzz/fuzz-summary.tsv ] ||
    printf 'date\ttarget\tseconds\texecutions\tedges\tcorpus\tresult\n' >build-fuzz/fuzz-summary.tsv
  for target in "${FUZZ_TARGETS[@]}"; do
    [ "$only" = all ] || [ "$only" = "$target" ] || continue
    local corpus=build-fuzz/corpus/$target findings=build-fuzz/findings/$target
    local seeds=build-fuzz/seeds/$target extra=() f
    mkdir -p "$corpus" "$findings" "$seeds"
    for f in $(fuzz_seed_dirs "$target"); do
      if [ -f "$f" ]; then cp "$f" "$seeds/"; elif [ -n "${CI:-}" ]; then
        log "CI is set but the seed file $f is missing"
        return 1
      fi
    done
    [ -d "tests/fuzz/regressions/$target" ] && extra+=("tests/fuzz/regressions/$target")
    log "fuzzing $target for $seconds s${GRASPMAP_FUZZ_SEED:+ from seed $GRASPMAP_FUZZ_SEED}"
    local result=ok seed_option=()
    # A fixed seed fixes libFuzzer's first draws; it does not make the campaign repeatable (the
    # feedback differs from run to run, docs/RELIABILITY.md).
    [ -n "${GRASPMAP_FUZZ_SEED:-}" ] && seed_option=(-seed="$GRASPMAP_FUZZ_SEED")
    # shellcheck disable=SC2046  # fuzz_options holds several options
    GRASPMAP_FUZZ_TARGET=$target TMPDIR=$PWD/build-fuzz/tmp \
      ASAN_OPTIONS=$(fuzz_asan_options "$target") \
      UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
      build-fuzz/bin/fuzz_graspmap -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      "${seed_option[@]}" \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$findings/" \
      $(fuzz_options "$target") "$corpus" "$seeds" "${extra[@]}" \
      >"build-fuzz/$target.log" 2>&1 || result=FAILED
    local executions edges
    executions=$(sed -n 's/^stat::number_of_executed_units: *//p' "build-fuzz/$target.log" | tail -n 1)
    edges=$(grep -o 'cov: [0-9]*' "build-fuzz/$target.log" | tail -n 1 | cut -d' ' -f2 || true)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$(date -u +%FT%TZ)" "$target" "$seconds" \
      "${executions:-?}" "${edges:-?}" "$(ls "$corpus" | wc -l)" "$result" >>build-fuzz/fuzz-summary.tsv
    if [ "$result" != ok ]; then
      log "$target FAILED: see build-fuzz/$target.log and $findings/"
      grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error)' "build-fuzz/$target.log" | head -n 5 >&2 || true
      # A target with a known open finding (its input in tests/fuzz/open/TARGET, the defect in
      # docs/RELIABILITY.md) is reported but does not fail the campaign until it is fixed.
      if [ -d "tests/fuzz/open/$target" ]; then
        log "$target has a known open finding (tests/fuzz/open/$target, docs/RELIABILITY.md)"
      else
        failed+=("$target")
      fi
    fi
  done
  column -t -s $'\t' build-fuzz/fuzz-summary.tsv | tail -n "${#FUZZ_TARGETS[@]}" >&2
  if ((${#failed[@]})); then
    log "fuzzing found defects in: ${failed[*]}"
    return 1
  fi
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
  fuzz)
    deps
    shift
    fuzz "$@"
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
    echo "usage: $0 demo|test|deps|build|bench|fuzz" >&2
    exit 2
    ;;
esac
