#!/bin/bash
# Benchmark (not a timed test): the 2D dam break of shared/bench/peers/sph/SCENE.md with cfsim
# and with PySPH in the same invocation, at dx = 0.02 and 0.01, with 1 and 2 threads.
# Prints one line per run and, per (dx, threads), the ratios cfsim/PySPH of particle-steps per
# second and of time to solution (wall particles counted, as in the scene file), with the fronts.
#
# Usage: bench/sph_dambreak.sh [REPEATS=3] [DX list="0.02 0.01"] [THREADS list="1 2"]
# Env: CFSIM=build/bin/cfsim, PEERS=../shared/bench/peers, OUT=<work folder>,
#      CFSIM_ARGS (more cfsim options, e.g. "--set sph.pressure=implicit" for the implicit pressure)
set -u
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
REPEATS=${1:-3}
DXS=${2:-"0.02 0.01"}
THREADS=${3:-"1 2"}
CFSIM=${CFSIM:-$ROOT/build/bin/cfsim}
CFSIM_ARGS=${CFSIM_ARGS:-}
PEERS=${PEERS:-$ROOT/../shared/bench/peers}
OUT=${OUT:-$(mktemp -d)}
PY=/usr/bin/python3
mkdir -p "$OUT"

run_cfsim() {  # dx threads rep
  local d="$OUT/cfsim_dx$1_t$2_r$3"
  rm -rf "$d"
  "$CFSIM" run "$ROOT/configs/verification/dam_break.yaml" -o "$d" -q --threads "$2" \
    --set sph.spacing="$1" --set output.vtk_interval=0 --set output.vtk=false $CFSIM_ARGS >/dev/null 2>&1 || { echo "cfsim dx=$1 FAILED"; return; }
  $PY - "$d" "$2" "$1" <<'PYEOF'
import json, sys
d, t, dx = sys.argv[1:4]
s = json.load(open(d + '/summary.json')); m = s['metrics']
print('cfsim threads=%s dx=%s N=%d n_fluid=%d n_wall=%d steps=%d wall_s=%.2f psteps_per_s=%.4g front_T1=%.3f front_T2=%.3f front_T3=%.3f'
      % (t, dx, s['particles']['total'], s['particles']['fluid'], s['particles']['boundary'], s['steps'], s['wall_s'],
         s['particle_steps_per_second'], m['front_Z_T1'], m['front_Z_T2'], m['front_Z_T3']))
PYEOF
}

{
  for dx in $DXS; do
    for t in $THREADS; do
      for r in $(seq 1 "$REPEATS"); do run_cfsim "$dx" "$t" "$r"; done
    done
  done
  OUT="$OUT/pysph" bash "$PEERS/sph/run_pysph.sh" "$REPEATS" "$DXS" "$THREADS"
} | tee "$OUT/runs.txt"

$PY - "$OUT/runs.txt" <<'PYEOF'
import re, statistics, sys
runs = {}
for line in open(sys.argv[1]):
    m = re.match(r'(cfsim|pysph) threads=(\d+) dx=(\S+) .*steps=(\d+) wall_s=(\S+) psteps_per_s=(\S+) front_T1=(\S+) front_T2=(\S+) front_T3=(\S+)', line)
    if m:
        code, t, dx, steps, wall, ps, z1, z2, z3 = m.groups()
        runs.setdefault((code, dx, t), []).append((float(wall), float(ps), int(steps), z1, z2, z3))
print('\nmedians; ratio > 1: cfsim faster. Martin & Moyce: Z = 1.33, 2.30, 3.64 at T = 1, 2, 3')
print('%-6s %-3s %10s %10s %12s %12s %8s %8s  %s' % ('dx', 'thr', 'cfsim s', 'pysph s', 'cfsim ps/s', 'pysph ps/s',
                                                   'ps ratio', 'tts ratio', 'fronts cfsim | pysph'))
for (code, dx, t), v in sorted(runs.items()):
    if code != 'cfsim' or ('pysph', dx, t) not in runs:
        continue
    p = runs[('pysph', dx, t)]
    cw, cp = statistics.median(x[0] for x in v), statistics.median(x[1] for x in v)
    pw, pp = statistics.median(x[0] for x in p), statistics.median(x[1] for x in p)
    print('%-6s %-3s %10.2f %10.2f %12.4g %12.4g %8.2f %8.2f  %s | %s' % (dx, t, cw, pw, cp, pp, cp / pp, pw / cw,
          ' '.join(v[0][3:]), ' '.join(p[0][3:])))
PYEOF
