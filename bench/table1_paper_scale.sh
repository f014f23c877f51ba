#!/usr/bin/env bash
# Table 1 at the paper's scale (issue 15, item 5): 20,000-grasp maps, 1,000 grasps per planner,
# for the built-in sphere, banana, mug and martini with the default hand, resumable over several
# sessions that each end with their processes killed.
#
#   bench/table1_paper_scale.sh [DIR]        (DIR defaults to /work/pin/t1-20k)
#   touch DIR/STOP                           stop (the running build checkpoints and exits)
#   rm -f DIR/STOP; bench/table1_paper_scale.sh DIR   resume
#
# One `bench table1` per object, in the order sphere, banana, mug, martini (the cheap maps
# first, the martini's ~6.5 CPU hours last). Each builds its map in the bench's own cache
# (DIR/cache) exactly as a single `bench table1` would (the bench's planner set-up, seed 1, one
# run of 20,000 grasps: the same file, keyed by the same fingerprint), checkpointing the build
# every 30 s beside the cache file (DIR/cache/OBJ-HASH.h5.checkpoint). A killed run loses at most
# 30 s of its map build (a stop through DIR/STOP or SIGTERM loses nothing) and the next run
# resumes it; the map is the same bit for bit as one uninterrupted build. A killed run of the
# measured planners (after the map) starts them again. An object's results are written
# atomically to DIR/results/OBJ.json and OBJ.md and a finished object is skipped. When all four
# are there, DIR/table1_20k.json (the four rows under the common options) and DIR/table1_20k.md
# are written.
#
# Everything runs at nice 19 with --threads 1 (idle CPU only). Progress with UTC timestamps goes
# to DIR/progress.log: every 5 minutes the running build's grasps and attempts (read from its
# checkpoint) and the process's CPU seconds. The binary: $GRASPMAP, else this checkout's
# build/bin/graspmap. T1_OBJECTS, T1_MAP_GRASPS, T1_GRASPS and T1_REPORT_EVERY override the
# objects, sizes and progress interval, for trying the script out in another DIR.
set -u -o pipefail

DIR=${1:-/work/pin/t1-20k}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
GRASPMAP=${GRASPMAP:-$HERE/../build/bin/graspmap}
read -r -a OBJECTS <<<"${T1_OBJECTS:-sphere banana mug martini}"
MAP_GRASPS=${T1_MAP_GRASPS:-20000}
GRASPS=${T1_GRASPS:-1000}
SEED=1
POLL=10                                # seconds between looks at the stop-file
REPORT_EVERY=${T1_REPORT_EVERY:-300}   # seconds between progress lines

# With the kernel's autogroups (Linux, sched_autogroup_enabled) nice only orders the processes of
# one session: a job started with setsid is a group of its own and shares the CPU evenly with
# every other session, nice 19 or not (a clean-clone CI run beside this job took 62 minutes
# instead of about 43). The group's own nice value makes it take idle CPU only.
if [ -w /proc/self/autogroup ]; then echo 19 >/proc/self/autogroup 2>/dev/null || true; fi

mkdir -p "$DIR/cache" "$DIR/results" "$DIR/logs"
LOG=$DIR/progress.log
log() { printf '%s %s\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$*" >>"$LOG"; }

exec 9>"$DIR/lock"
if ! flock -n 9; then
  echo "table1_paper_scale: another run holds $DIR/lock" >&2
  exit 1
fi
if [[ ! -x $GRASPMAP ]]; then
  log "error: no graspmap binary at $GRASPMAP"
  exit 1
fi

CHILD=
on_signal() {
  log "signal: stopping"
  [[ -n $CHILD ]] && kill -TERM "$CHILD" 2>/dev/null
  [[ -n $CHILD ]] && wait "$CHILD" 2>/dev/null
  exit 130
}
trap on_signal TERM INT HUP

# CPU seconds (user + system) of process $1, empty when it is gone.
cpu_seconds() {
  local stat
  stat=$(cat "/proc/$1/stat" 2>/dev/null) || return 0
  stat=${stat##*) }
  read -r -a f <<<"$stat"
  echo $(((f[11] + f[12]) / $(getconf CLK_TCK)))
}

# "grasps G attempts A" from a map build's checkpoint (its layout: a 32-byte magic line, the
# build's identity, the next attempt and the number of grasps found, as 64-bit integers).
checkpoint_progress() {
  local file=$1 values
  [[ -f $file ]] || return 0
  values=$(od -An -t u8 -j 40 -N 16 "$file" 2>/dev/null | xargs) || return 0
  read -r attempts grasps <<<"$values"
  [[ -n ${grasps:-} ]] && echo "grasps $grasps attempts $attempts"
}

run_object() {
  local object=$1
  local json=$DIR/results/$object.json md=$DIR/results/$object.md
  local err=$DIR/logs/$object.stderr
  if [[ -s $json && -s $md ]]; then
    log "$object: done before ($json), skipped"
    return 0
  fi
  log "$object: bench table1 --map-grasps $MAP_GRASPS --grasps $GRASPS (nice 19, 1 thread)"
  nice -n 19 "$GRASPMAP" bench table1 --objects "$object" --map-grasps "$MAP_GRASPS" \
    --grasps "$GRASPS" --seed "$SEED" --threads 1 --cache-dir "$DIR/cache" \
    --out "$json.tmp" >"$md.tmp" 2>>"$err" &
  CHILD=$!
  local last=$SECONDS stopped=0
  while kill -0 "$CHILD" 2>/dev/null; do
    sleep "$POLL" &
    wait $!
    if [[ -e $DIR/STOP && $stopped == 0 ]]; then
      log "$object: stop-file $DIR/STOP found, stopping (the build checkpoints)"
      kill -TERM "$CHILD" 2>/dev/null
      stopped=1
    fi
    if ((SECONDS - last >= REPORT_EVERY)); then
      last=$SECONDS
      local cp progress cpu
      cp=$(ls -t "$DIR"/cache/"$object"-*.h5.checkpoint 2>/dev/null | head -1)
      progress=$([[ -n $cp ]] && checkpoint_progress "$cp")
      cpu=$(cpu_seconds "$CHILD")
      [[ -n $cpu ]] &&
        log "$object: running, cpu $cpu s${progress:+, map checkpoint $progress}"
    fi
  done
  wait "$CHILD"
  local rc=$?
  CHILD=
  grep -h "$object: built the map\|$object: reused\|$object: rebuilt" "$err" | tail -1 |
    sed 's/^/  /' >>"$LOG"
  if ((stopped)); then
    log "$object: stopped (exit $rc); rerun to resume"
    exit 0
  fi
  if ((rc != 0)); then
    log "$object: failed (exit $rc), see $err"
    exit 1
  fi
  mv -f "$json.tmp" "$json" && mv -f "$md.tmp" "$md"
  log "$object: done, $json"
}

log "start: $GRASPMAP ($("$GRASPMAP" --version 2>/dev/null | head -1)), DIR $DIR, pid $$"
for object in "${OBJECTS[@]}"; do
  if [[ -e $DIR/STOP ]]; then
    log "stop-file $DIR/STOP found, stopping before $object"
    exit 0
  fi
  run_object "$object"
done

# The four objects' rows under their common options, as one `bench table1` would write them.
python3 - "$DIR" "${OBJECTS[@]}" <<'EOF'
import json, os, sys
d, objects = sys.argv[1], sys.argv[2:]
parts = [json.load(open(os.path.join(d, "results", o + ".json"))) for o in objects]
combined = {"options": dict(parts[0]["options"], objects=objects),
            "rows": [row for p in parts for row in p["rows"]]}
for p in parts[1:]:
    a = dict(p["options"], objects=None); b = dict(parts[0]["options"], objects=None)
    if a != b: sys.exit("the objects' runs have different options")
tmp = os.path.join(d, "table1_20k.json.tmp")
json.dump(combined, open(tmp, "w"), indent=2)
os.replace(tmp, os.path.join(d, "table1_20k.json"))
EOF
rc=$?
if ((rc != 0)); then
  log "combining the results failed"
  exit 1
fi
for object in "${OBJECTS[@]}"; do cat "$DIR/results/$object.md"; echo; done >"$DIR/table1_20k.md.tmp" &&
  mv -f "$DIR/table1_20k.md.tmp" "$DIR/table1_20k.md"
log "all done: $DIR/table1_20k.json and $DIR/table1_20k.md"
