#!/bin/bash
# Benchmark (not a timed test): the full L-flow of mortar No.5 (configs/lflow/series5_vgm_slip.yaml,
# 3 836 particles, implicit viscosity), 1 000 steps from the start, with the default OpenMP wait
# policy (OMP_WAIT_POLICY and GOMP_SPINCOUNT unset). Times the steps (summary.json's wall_s: the run
# loop, without the set-up), medians of REPEATS runs, of:
#   this build with 1 and 2 threads, and the build of revision BASE (built here in a worktree) with 1;
#   this build with 1 and 2 threads beside one busy process (a busy loop this script starts).
# Prints each run and the ratios: 1 thread against BASE, 2 threads against 1, and 2 threads against 1
# under load.
#
# Usage: bench/sph_implicit_scaling.sh [REPEATS=3] [STEPS=1000]
# Env: CFSIM=build/bin/cfsim, BASE=e4db852 (the revision before the solver work), BASE_CFSIM=<a build of
# BASE, instead of building it>, OUT=<work folder>
set -u
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
REPEATS=${1:-3}
STEPS=${2:-1000}
CFSIM=${CFSIM:-$ROOT/build/bin/cfsim}
BASE=${BASE:-e4db852}
OUT=${OUT:-$(mktemp -d)}
PY=/usr/bin/python3
SCENE=$ROOT/configs/lflow/series5_vgm_slip.yaml
unset OMP_WAIT_POLICY GOMP_SPINCOUNT OMP_NUM_THREADS
mkdir -p "$OUT"

base_dir=$ROOT/build/bench-base-$BASE
if [ -z "${BASE_CFSIM:-}" ] && [ ! -x "$base_dir/build/bin/cfsim" ]; then
  echo "building $BASE in $base_dir (once)" >&2
  rm -rf "$base_dir"
  git -C "$ROOT" worktree add --detach -f "$base_dir" "$BASE" >/dev/null 2>&1 || { echo "cannot check out $BASE" >&2; exit 1; }
  cmake -S "$base_dir" -B "$base_dir/build" -G Ninja -DBUILD_TESTING=OFF >/dev/null &&
    cmake --build "$base_dir/build" >/dev/null || { echo "cannot build $BASE" >&2; exit 1; }
fi
BASE_CFSIM=${BASE_CFSIM:-$base_dir/build/bin/cfsim}

step_ms() {  # label binary threads rep -> prints "label ms"
  local d="$OUT/$1_r$4"
  rm -rf "$d"
  "$2" run "$SCENE" -o "$d" -q --threads "$3" --set time.max_steps="$STEPS" --set output.vtk=false >/dev/null 2>&1 ||
    { echo "$1 FAILED" >&2; return; }
  $PY -c "import json,sys; s=json.load(open('$d/summary.json')); print('$1', 1e3*s['wall_s']/s['steps'], s.get('implicit_viscosity',{}).get('linear_iterations_mean'))"
}

BUSY=
busy_start() { (while :; do :; done) & BUSY=$!; }
busy_stop() { [ -n "$BUSY" ] && kill "$BUSY" 2>/dev/null && wait "$BUSY" 2>/dev/null; BUSY=; }
trap 'busy_stop' EXIT

{
  for r in $(seq 1 "$REPEATS"); do
    step_ms base_1 "$BASE_CFSIM" 1 "$r"
    step_ms new_1 "$CFSIM" 1 "$r"
    step_ms new_2 "$CFSIM" 2 "$r"
  done
  busy_start
  for r in $(seq 1 "$REPEATS"); do
    step_ms loaded_new_1 "$CFSIM" 1 "$r"
    step_ms loaded_new_2 "$CFSIM" 2 "$r"
  done
  busy_stop
} | tee "$OUT/runs.txt" | while read -r label ms it; do printf '%-14s %8.3f ms/step  CG iterations/solve %s\n' "$label" "$ms" "$it"; done

$PY - "$OUT/runs.txt" <<'PYEOF'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    label, ms, _ = line.split()
    runs.setdefault(label, []).append(float(ms))
med = {k: statistics.median(v) for k, v in runs.items()}
for k in ("base_1", "new_1", "new_2", "loaded_new_1", "loaded_new_2"):
    if k in med:
        print(f"median {k:<13} {med[k]:8.3f} ms/step ({len(runs[k])} runs)")
def ratio(a, b, what):
    if a in med and b in med:
        print(f"{what}: {med[a] / med[b]:.2f}")
ratio("base_1", "new_1", "1 thread, speed-up over the base revision (base / new)")
ratio("new_1", "new_2", "2 threads, speed-up over 1 thread (1 / 2)")
ratio("loaded_new_2", "loaded_new_1", "under load, 2-thread time over 1-thread time")
PYEOF
