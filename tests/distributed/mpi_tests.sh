#!/usr/bin/env bash
# Distributed builds under mpirun against one process (CTest label mpi; tests/distributed/
# CMakeLists.txt registers one CTest test per case).
#   mpi_tests.sh CLI MPIEXEC WORKDIR CASE
# Cases: reference (the single-process maps the others compare with), grasp-map, capmap,
# grasp-map-resume, capmap-resume, plain-run.
set -euo pipefail
cli=$1 mpiexec=$2 dir=$3 case=$4
mkdir -p "$dir"
cd "$dir"
# As root, Open MPI's mpirun refuses to start without these; --oversubscribe lets 3 ranks share
# 2 cores.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun=("$mpiexec" --oversubscribe)

# The maps: a grasp map of 150 grasps on the mug (hand-aware sampling, about 1 CPU second) and
# a 10 cm capability map with the warm-started numeric IK on a coarse sphere (30 points, 2
# rolls: about 15 CPU seconds, long enough to kill a rank in the middle).
grasp_map_setup=(map build --object mug --sampler hand --seed 3)
grasp_map=("${grasp_map_setup[@]}" --grasps 150)
capmap=(capmap build --voxel 0.1 --points 30 --rolls 2 --solver numeric)

fail() { echo "FAIL: $*" >&2; exit 1; }
same() {  # file, reference: byte for byte (the HDF5 writer records no times)
  cmp "$1" "$2" || fail "$1 differs from the single-process $2"
  echo "$1 is byte-identical to $2"
}

# Starts `mpirun -n N cmd...` in the background, waits until CHECKPOINT exists, kills the rank
# RANK with SIGKILL and checks that the job fails and leaves no output file.
kill_rank_after_checkpoint() {  # ranks, rank, checkpoint, out, command...
  local ranks=$1 rank=$2 checkpoint=$3 out=$4
  shift 4
  rm -f "$checkpoint" "$out"
  "${mpirun[@]}" -n "$ranks" "$@" --out "$out" >killed.out 2>killed.err &
  local job=$!
  for _ in $(seq 600); do [ -e "$checkpoint" ] && break; sleep 0.1; done
  [ -e "$checkpoint" ] || { kill "$job" 2>/dev/null || true; fail "no checkpoint within 60 s"; }
  local victim=""
  for pid in $(pgrep -P "$job"); do
    if tr '\0' '\n' <"/proc/$pid/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$rank"; then
      victim=$pid
    fi
  done
  [ -n "$victim" ] || { kill "$job" 2>/dev/null || true; fail "rank $rank not found among mpirun's children"; }
  kill -KILL "$victim"
  local status=0
  wait "$job" || status=$?
  cat killed.err >&2
  ((status != 0)) || fail "the job succeeded although rank $rank was killed"
  grep -q "rank $rank .*exited on signal 9" killed.err || fail "mpirun did not say which rank died"
  [ ! -e "$out" ] || fail "a job with a dead rank wrote $out"
  [ -e "$checkpoint" ] || fail "the checkpoint is gone"
  echo "killed rank $rank (pid $victim): the job failed with status $status, no $out"
}

case $case in
  reference)
    "$cli" "${grasp_map[@]}" --threads 2 --out grasp_map_ref.h5 >/dev/null
    "$cli" "${capmap[@]}" --threads 2 --out capmap_ref.h5 >/dev/null
    ;;
  grasp-map)  # 3 ranks x 1 thread and 2 ranks x 2 threads against 1 process x 2 threads
    rm -f gm3.h5 gm2.h5
    "${mpirun[@]}" -n 3 "$cli" "${grasp_map[@]}" --threads 1 --out gm3.h5 >gm3.json
    same gm3.h5 grasp_map_ref.h5
    grep -q '"ranks":3' gm3.json || fail "gm3.json does not report 3 ranks"
    "${mpirun[@]}" -n 2 "$cli" "${grasp_map[@]}" --threads 2 --out gm2.h5 >/dev/null
    same gm2.h5 grasp_map_ref.h5
    [ ! -e gm3.h5.checkpoint ] || fail "a finished build left its checkpoint"
    ;;
  capmap)
    rm -f cm3.h5
    "${mpirun[@]}" -n 3 "$cli" "${capmap[@]}" --threads 1 --out cm3.h5 >cm3.json
    same cm3.h5 capmap_ref.h5
    grep -q '"ranks":3' cm3.json || fail "cm3.json does not report 3 ranks"
    ;;
  grasp-map-resume)  # killed under 3 ranks, resumed under 2
    # The killed build asks for far more grasps than the map's 150 (--grasps is not part of
    # the checkpoint's key), so it is still running when its checkpoint appears however fast
    # the machine: the 150-grasp build alone can end before its first checkpoint. The rerun
    # resumes it and keeps the first 150 grasps in attempt order, or plans the rest.
    kill_rank_after_checkpoint 3 1 gmk.h5.checkpoint gmk.h5 "$cli" "${grasp_map_setup[@]}" \
      --grasps 1000000 --threads 1 --checkpoint-seconds 0.2
    "${mpirun[@]}" -n 2 "$cli" "${grasp_map[@]}" --threads 1 --out gmk.h5 >gmk.json
    grep -q '"resumed"' gmk.json || fail "the rerun did not resume"
    same gmk.h5 grasp_map_ref.h5
    ;;
  capmap-resume)  # killed under 3 ranks, resumed under 2
    kill_rank_after_checkpoint 3 2 cmk.h5.checkpoint cmk.h5 "$cli" "${capmap[@]}" \
      --threads 1 --checkpoint-seconds 0.2
    "${mpirun[@]}" -n 2 "$cli" "${capmap[@]}" --threads 1 --out cmk.h5 >cmk.json
    grep -q '"voxels_resumed":[1-9]' cmk.json || fail "the rerun did not resume"
    same cmk.h5 capmap_ref.h5
    ;;
  plain-run)  # without a launcher: the same map, no MPI start-up, nothing on stderr
    rm -f plain.h5
    env -u OMPI_COMM_WORLD_SIZE -u PMI_SIZE -u PMIX_RANK "$cli" "${grasp_map[@]}" --threads 2 \
      --out plain.h5 >plain.json 2>plain.err
    same plain.h5 grasp_map_ref.h5
    [ ! -s plain.err ] || fail "a plain run printed on stderr: $(cat plain.err)"
    ! grep -q distributed plain.json || fail "a plain run reports a distributed build"
    ;;
  *) fail "unknown case $case" ;;
esac
