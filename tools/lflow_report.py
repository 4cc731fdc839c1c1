#!/usr/bin/python3
"""Runs the L-flow cases of configs/lflow/ one at a time and writes their table and plot.

    tools/lflow_report.py --variant quick --runs /tmp/lflow_quick --md docs/lflow_quick.md
    tools/lflow_report.py --runs /tmp/lflow_full --cases series5_vgm_slip --threads 2

A case whose folder already holds a summary.json is not run again (delete it to rerun). The
dissertation gives no final distance as a number (its curves are in missing figures): the table
holds the orderings SPEC §5.5 states, checked on the runs there are.
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SERIES = (5, 6, 7)
MODELS = ("vgm_slip", "bingham_slip", "vgm_free_slip", "vgm_no_slip")


def run_case(args, case, folder):
    if os.path.exists(os.path.join(folder, "summary.json")):
        return
    cmd = [args.cfsim, "run", os.path.join(ROOT, "configs", "lflow", case + ".yaml"), "-o", folder, "-q", "--threads", str(args.threads)]
    if args.variant:
        cmd += ["--variant", args.variant]
    for s in args.set:
        cmd += ["--set", s]
    print(" ".join(cmd), flush=True)
    subprocess.run(cmd, check=False)


def load(folder):
    path = os.path.join(folder, "summary.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        s = json.load(f)
    front = []
    with open(os.path.join(folder, "front.csv")) as f:
        next(f)
        for line in f:
            t, x = line.split(",")[:2]
            front.append((float(t), 1e3 * float(x)))
    return s, front


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--runs", required=True, help="folder of the run folders (one per case)")
    p.add_argument("--variant", default="", help="scene variant, e.g. quick; empty: the full scenes")
    p.add_argument("--set", action="append", default=[], help="KEY.PATH=VALUE passed to every run")
    p.add_argument("--cases", nargs="*", default=[f"series{s}_{m}" for s in SERIES for m in MODELS])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--cfsim", default=os.path.join(ROOT, "build", "bin", "cfsim"))
    p.add_argument("--no-run", action="store_true", help="only tabulate the runs there are")
    p.add_argument("--md", help="write the table here (markdown); default stdout")
    p.add_argument("--png", help="plot the front against time here")
    a = p.parse_args()
    os.makedirs(a.runs, exist_ok=True)
    if not a.no_run:
        for case in a.cases:
            run_case(a, case, os.path.join(a.runs, case))
    res = {c: load(os.path.join(a.runs, c)) for c in a.cases}
    out = []
    w = out.append
    w(f"Runs in `{a.runs}`" + (f", variant `{a.variant}`" if a.variant else "") + "".join(f", `--set {x}`" for x in a.set) + ".\n")
    w("| case | mortar particles | final front (mm) | stopped | stop time (s) | steps | wall (s) | threads | particle-steps/s | CG iterations (mean) |")
    w("|---|---|---|---|---|---|---|---|---|---|")
    for c, r in res.items():
        if r is None:
            w(f"| {c} | not run | | | | | | | | |")
            continue
        s, _ = r
        m = s["metrics"]
        iv = s.get("implicit_viscosity", {})
        stop = f"{m['front_stop_time_s']:.2f}" if m.get("front_stopped") else "-"
        w(f"| {c} | {s['particles']['fluid']} | {m['front_distance_mm']:.1f} | {'yes' if m.get('front_stopped') else 'no'} | {stop} | "
          f"{s['steps']} | {s['wall_s']:.0f} | {s['threads']} | {s['particle_steps_per_second']:.3g} | {iv.get('linear_iterations_mean', float('nan')):.1f} |")
    w("")
    d = {c: r[0]["metrics"]["front_distance_mm"] for c, r in res.items() if r is not None}
    checks = []
    for m in ("vgm_slip", "bingham_slip"):
        k = [f"series{s}_{m}" for s in SERIES]
        if all(x in d for x in k):
            checks.append((f"{m}: distance grows with W/C, No.5 < No.6 < No.7 (SPEC §5.5)", d[k[0]] < d[k[1]] < d[k[2]],
                           " < ".join(f"{d[x]:.1f}" for x in k)))
    for s in SERIES:
        k = [f"series{s}_vgm_no_slip", f"series{s}_vgm_slip", f"series{s}_vgm_free_slip"]
        if all(x in d for x in k):
            checks.append((f"No.{s}: no-slip < slip resistance", d[k[0]] < d[k[1]], " / ".join(f"{d[x]:.1f}" for x in k[:2])))
            checks.append((f"No.{s}: slip resistance within 5 % of free slip (Table 5.1's tau_sy, eta_s are small)",
                           abs(d[k[1]] - d[k[2]]) <= 0.05 * d[k[2]], " / ".join(f"{d[x]:.1f}" for x in k[1:])))
        k = [f"series{s}_bingham_slip", f"series{s}_vgm_slip"]
        if all(x in d for x in k) and s in (6, 7):
            checks.append((f"No.{s}: VGM slightly beyond Bingham (SPEC §5.5)", d[k[1]] > d[k[0]], f"VGM {d[k[1]]:.1f}, Bingham {d[k[0]]:.1f}"))
    if checks:
        w("| ordering | reproduced | values (mm) |")
        w("|---|---|---|")
        for name, ok, vals in checks:
            w(f"| {name} | {'yes' if ok else 'NO'} | {vals} |")
        w("")
    text = "\n".join(out) + "\n"
    if a.md:
        with open(a.md, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axs = plt.subplots(1, len(MODELS), figsize=(4 * len(MODELS), 3.2), sharey=True)
        for ax, m in zip(axs, MODELS):
            for s in SERIES:
                r = res.get(f"series{s}_{m}")
                if r:
                    ax.plot([t for t, _ in r[1]], [x for _, x in r[1]], label=f"No.{s}")
            ax.set_title(m)
            ax.set_xlabel("t (s)")
            ax.grid(alpha=0.3)
        axs[0].set_ylabel("front beyond the gate (mm)")
        axs[0].legend()
        fig.tight_layout()
        fig.savefig(a.png, dpi=90)


if __name__ == "__main__":
    main()
