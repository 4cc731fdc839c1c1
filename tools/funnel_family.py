#!/usr/bin/python3
"""Runs the funnel family of configs/funnel/cases.yaml (issue 6) and tabulates it.

For each seed: the fill (configs/funnel/fill.yaml) settles a bed; for each case (series, standing
time) the funnel scene runs on that bed with the same seed. Writes, under --out:
  fill_seed<S>/, <series>_<time>min_seed<S>/   the runs (summary.json, balance.csv)
  funnel_cases.csv                              one row per run
  funnel_table.md                               mean +- standard deviation over the seeds per case
  funnel_outflow.png                            outflow mass against time, every run
Runs one simulation at a time (the machine is shared); `nice -n 10` it for long families.

  /usr/bin/python3 tools/funnel_family.py --variant quick --out out/funnel_quick [--series 1] [--threads 2]
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cfsim, scene, out, sets, threads, log, variant):
    if os.path.exists(os.path.join(out, "summary.json")):
        return json.load(open(os.path.join(out, "summary.json")))  # a family can be resumed
    cmd = [cfsim, "run", scene, "-o", out, "-q", "--threads", str(threads)] + (["--variant", variant] if variant != "full" else [])
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    log.write(" ".join(cmd) + f"\n  exit {p.returncode}, {time.time() - t0:.1f} s\n")
    log.flush()
    if p.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{p.stdout}{p.stderr}")
    return json.load(open(os.path.join(out, "summary.json")))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cases", default=os.path.join(ROOT, "configs/funnel/cases.yaml"))
    ap.add_argument("--variant", default="quick")
    ap.add_argument("--out", required=True)
    ap.add_argument("--cfsim", default=os.path.join(ROOT, "build/bin/cfsim"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--series", type=int, nargs="*", help="only these series")
    ap.add_argument("--times", type=float, nargs="*", help="only these standing times (min)")
    ap.add_argument("--seeds", type=int, nargs="*", help="only these seeds")
    a = ap.parse_args()
    cases = yaml.safe_load(open(a.cases))
    if a.variant not in cases["variants"]:
        sys.exit(f"{a.cases} has no variant {a.variant}; it has {cases['variants']}")
    os.makedirs(a.out, exist_ok=True)
    log = open(os.path.join(a.out, "runs.log"), "a")
    seeds = a.seeds or cases["seeds"]
    rows = []
    for seed in seeds:
        fill_dir = os.path.join(a.out, f"fill_seed{seed}")
        fill = run(a.cfsim, os.path.join(ROOT, cases["fill"]), fill_dir, {"run.seed": seed}, a.threads, log, a.variant)
        for s in cases["series"]:
            if a.series and s["series"] not in a.series:
                continue
            for t in s["times_min"]:
                if a.times and t not in a.times:
                    continue
                d = os.path.join(a.out, f"series{s['series']}_{t:g}min_seed{seed}")
                sets = {"regions.0.points": os.path.abspath(os.path.join(fill_dir, "points.txt")),
                        "dem.standing_time.preset": s["preset"], "dem.standing_time.time": f"{t:g} min", "run.seed": seed}
                j = run(a.cfsim, os.path.join(ROOT, cases["scene"]), d, sets, a.threads, log, a.variant)
                m = j["metrics"]
                rows.append({"series": s["series"], "time_min": t, "seed": seed, "particles": j["particles"]["total"],
                             "clumps": m.get("standing_time.clumps_made", 0), "bonds": m.get("standing_time.bonds_placed", 0),
                             "clumped_fraction": m.get("standing_time.clumped_fraction", 0),
                             "flocculated_fraction": m.get("standing_time.flocculated_fraction", 0),
                             "bond_kn_N_per_m3": m.get("standing_time.kn_N_per_m3.paste-paste", 0),
                             "bond_ks_N_per_m3": m.get("standing_time.ks_N_per_m3.paste-paste", 0),
                             "initial_mass_kg": m["initial_mass_kg"], "outflow_mass_kg": m["outflow_mass_kg"],
                             "flow_time_s": m["flow_time_s"], "mean_outflow_rate_kg_s": m["mean_outflow_rate_kg_s"],
                             "no_flow": m["no_flow"], "emptied": m["emptied"], "ended_by": j.get("ended_by", ""),
                             "steps": j["steps"], "wall_s": j["wall_s"], "fill_wall_s": fill["wall_s"],
                             "fill_kinetic_energy_J": fill["metrics"]["kinetic_energy_J"], "dir": d})
    with open(os.path.join(a.out, "funnel_cases.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    # Per case: mean +- sample standard deviation over the seeds, and how many seeds stopped.
    def ms(v):
        return f"{statistics.mean(v):.4g} ± {statistics.stdev(v):.2g}" if len(v) > 1 else f"{v[0]:.4g}"
    lines = [f"Variant `{a.variant}`, seeds {seeds}; mean ± standard deviation over the seeds.", "",
             "| series | t (min) | particles | clumps | initial mass (g) | outflow (g) | flow time (s) | mean rate (g/s) | no flow | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    keys = sorted({(r["series"], r["time_min"]) for r in rows})
    for k in keys:
        rs = [r for r in rows if (r["series"], r["time_min"]) == k]
        g = lambda n, f=1.0: [r[n] * f for r in rs]
        lines.append(f"| {k[0]} | {k[1]:g} | {ms(g('particles'))} | {ms(g('clumps'))} | {ms(g('initial_mass_kg', 1e3))} | "
                     f"{ms(g('outflow_mass_kg', 1e3))} | {ms(g('flow_time_s'))} | {ms(g('mean_outflow_rate_kg_s', 1e3))} | "
                     f"{sum(r['no_flow'] for r in rs)}/{len(rs)} | {ms(g('wall_s'))} |")
    open(os.path.join(a.out, "funnel_table.md"), "w").write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        series = sorted({r["series"] for r in rows})
        fig, axes = plt.subplots(1, len(series), figsize=(4 * len(series), 3.2), squeeze=False)
        for ax, s in zip(axes[0], series):
            times = sorted({r["time_min"] for r in rows if r["series"] == s})
            for ci, t in enumerate(times):
                for r in rows:
                    if r["series"] != s or r["time_min"] != t:
                        continue
                    data = list(csv.DictReader(open(os.path.join(r["dir"], "balance.csv"))))
                    ax.plot([float(x["t"]) for x in data], [1e3 * float(x["outflow_kg"]) for x in data], color=f"C{ci}",
                            lw=0.8, label=f"{t:g} min" if r["seed"] == seeds[0] else None)
            ax.set_title(f"series {s} ({a.variant})")
            ax.set_xlabel("t after the plug is pulled (s)")
            ax.set_ylabel("outflow mass (g)")
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "funnel_outflow.png"), dpi=110)
    except ImportError:
        pass


if __name__ == "__main__":
    main()
