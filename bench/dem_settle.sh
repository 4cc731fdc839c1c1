#!/bin/bash
# Benchmark (not a timed test): the dem-settle scene of shared/bench/peers/dem/SCENE.md (N = 20 000
# spheres settling into an open box, 20 000 steps of 1e-5 s) with cfsim and with LAMMPS in the same
# invocation: cfsim with 1 and 2 threads, LAMMPS with 1 and 2 MPI ranks (run_peers.sh runs it).
# Both read the positions that gen_scene.py writes. Prints one line per run and the ratios
# cfsim/LAMMPS of particle-steps per second (whole process) per core count, with the end state
# (KE, z_max, z_mean, contacts per particle) and cfsim's bytes per particle.
#
# Usage: bench/dem_settle.sh [REPEATS=3] [CORES list="1 2"] [N=20000]
# Env: CFSIM=build/bin/cfsim, PEERS=../shared/bench/peers, OUT=<work folder>, STEPS=20000
set -u
HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/.." && pwd)"
REPEATS=${1:-3}
CORES=${2:-"1 2"}
N=${3:-20000}
STEPS=${STEPS:-20000}
CFSIM=${CFSIM:-$ROOT/build/bin/cfsim}
PEERS=${PEERS:-$ROOT/../shared/bench/peers}
OUT=${OUT:-$(mktemp -d)}
PY=/usr/bin/python3
mkdir -p "$OUT"
$PY "$PEERS/dem/gen_scene.py" "$N" "$OUT" >/dev/null || exit 1

# The scene as SCENE.md states it: five planes, per-pair linear contacts (k_t = 2/7 k_n, no
# tangential dashpot, e = 0.3 for both pair types, no clamping), dt = 1e-5 s, no other damping.
$PY - "$OUT" "$N" "$STEPS" <<'PYEOF'
import sys
out, n, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
a, nx = 3.3e-3, {20000: 20, 80000: 40}[n]
L = (nx + 1) * a
law = "law: linear, normal_stiffness: 2000, shear_stiffness: 571.428571, damping: restitution, restitution: 0.3"
walls = {"floor": "[0, 0, 0], normal: [0, 0, 1]", "x_lo": "[0, 0, 0], normal: [1, 0, 0]",
         "x_hi": "[%.10g, 0, 0], normal: [-1, 0, 0]" % L, "y_lo": "[0, 0, 0], normal: [0, 1, 0]",
         "y_hi": "[0, %.10g, 0], normal: [0, -1, 0]" % L}
s = ["name: dem-settle", "method: dem", "dimension: 3",
     "domain: {min: [-0.001, -0.001, -0.001], max: [%.10g, %.10g, 0.2]}" % (L + 0.001, L + 0.001),
     "gravity: [0, 0, -9.81]", "dem:", "  skin: 0.3 mm", "  combine: per_pair", "  walls:"]
s += ["    %s: {plane: {point: %s}}" % (k, v) for k, v in walls.items()]
s += ["  contacts:", "    - {between: [grains, grains], %s, friction: 0.2}" % law]
s += ["    - {between: [grains, %s], %s, friction: 0.4}" % (k, law) for k in walls]
s += ["materials: {grains: {density: 2088}}",
      "regions: [{material: grains, radius: 1.5 mm, points: xyz.settle_%d}]" % n,
      "time: {end: %.10g, dt_max: 1e-5, max_steps: %d}" % (steps * 1e-5 * 1.001, steps),
      "output: {vtk: false}"]
open("%s/dem_settle_%d.yaml" % (out, n), "w").write("\n".join(s) + "\n")
PYEOF

run_cfsim() {  # threads rep
  local d="$OUT/cfsim_t$1_r$2"
  rm -rf "$d"
  /usr/bin/time -v -o "$d.time" "$CFSIM" run "$OUT/dem_settle_$N.yaml" -o "$d" -q --threads "$1" >/dev/null 2>"$d.err" ||
    { echo "cfsim threads=$1 FAILED (see $d.err)"; return; }
  $PY - "$d" "$1" <<'PYEOF'
import json, re, sys
d, t = sys.argv[1:3]
s = json.load(open(d + '/summary.json')); m = s['metrics']
tv = open(d + '.time').read()
h, mi, se = (['0'] + re.search(r'Elapsed \(wall clock\) time.*: (\S+)', tv).group(1).split(':'))[-3:]
wall = 3600 * float(h) + 60 * float(mi) + float(se)
rss = float(re.search(r'Maximum resident set size \(kbytes\): (\d+)', tv).group(1)) / 1024
cpu = sum(float(re.search(k + r': (\S+)', tv).group(1)) for k in ('User time \\(seconds\\)', 'System time \\(seconds\\)'))
ps = s['particles']['total'] * s['steps']
print('cfsim cores=%s N=%d steps=%d wall_s=%.2f loop_s=%.2f psteps_per_s=%.4g cpu_s=%.2f psteps_per_cpu_s=%.4g '
      'bytes_per_particle=%d total_bytes_per_particle=%.0f peak_rss_mb=%.1f ke=%.4g zmax=%.4g zave=%.4g contacts_per_particle=%.3f build=%s/%s'
      % (t, s['particles']['total'], s['steps'], wall, s['wall_s'], ps / wall, cpu, ps / cpu,
         s['bytes_per_particle'], s['total_bytes_per_particle'], rss, m['kinetic_energy_J'], m['max_height_m'], m['mean_height_m'],
         m['contacts_per_particle'], s['git_revision'], s['instruction_set'].split()[0]))
PYEOF
}

echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
{
  for c in $CORES; do
    for r in $(seq 1 "$REPEATS"); do run_cfsim "$c" "$r"; done
    PLAN="lammps:$c:$N" REPS="$REPEATS" STEPS="$STEPS" WORK="$OUT" RESULTS="$OUT/peers.csv" bash "$PEERS/dem/run_peers.sh" |
      grep -v '^MEDIAN' | sed 's/^/peer /'
  done
} | tee "$OUT/runs.txt"
echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)"

# Medians per core count and the ratio cfsim / LAMMPS of particle-steps per second per core.
# On a loaded machine wall time measures the load as much as the code: the same ratio per CPU
# second (user + system, /usr/bin/time; LAMMPS's from peers.csv) is printed beside it.
$PY - "$OUT/runs.txt" "$OUT/peers.csv" "$STEPS" <<'PYEOF'
import csv, os, re, statistics as st, sys
rows = [l.split() for l in open(sys.argv[1]) if 'psteps_per_s=' in l and 'FAILED' not in l]
cpu = {}
for r in [l.split() for l in open(sys.argv[1]) if l.startswith('cfsim') and 'cpu_s=' in l]:
    d = dict(x.split('=', 1) for x in r if '=' in x)
    cpu.setdefault(d['cores'], []).append(float(d['psteps_per_cpu_s']))
peer_cpu = {}
if os.path.exists(sys.argv[2]):
    for r in csv.DictReader(open(sys.argv[2])):
        if r['code'] == 'lammps' and r['steps'] == sys.argv[3]:
            peer_cpu.setdefault(r['np'], []).append(int(r['N']) * int(r['steps']) / (float(r['user_s']) + float(r['sys_s'])))
def kv(r): return dict(x.split('=', 1) for x in r if '=' in x)
med = {}
for r in rows:
    d = kv(r)
    code = 'cfsim' if r[0] == 'cfsim' else r[1]
    cores = d.get('cores', d.get('np'))
    med.setdefault((code, cores), []).append(float(d['psteps_per_s']))
for (code, cores), v in sorted(med.items()):
    print('MEDIAN %s cores=%s runs=%d psteps_per_s=%.4g per_core=%.4g' % (code, cores, len(v), st.median(v), st.median(v) / int(cores)))
for cores in sorted({c for _, c in med}):
    if ('cfsim', cores) in med and ('lammps', cores) in med:
        print('RATIO cfsim/lammps cores=%s psteps_per_s=%.3f' % (cores, st.median(med[('cfsim', cores)]) / st.median(med[('lammps', cores)])))
    if cores in cpu and cores in peer_cpu:
        print('RATIO_CPU cfsim/lammps cores=%s psteps_per_cpu_s=%.3f (cfsim %.4g, lammps %.4g)'
              % (cores, st.median(cpu[cores]) / st.median(peer_cpu[cores]), st.median(cpu[cores]), st.median(peer_cpu[cores])))
PYEOF
