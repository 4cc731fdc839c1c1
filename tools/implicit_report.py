#!/usr/bin/python3
"""Implicit against explicit viscosity on the stiff SPH cases: step counts, wall time, their ratio
and the error of each, written to docs/implicit_viscosity.md and docs/implicit_viscosity.png.

Cases (configs/verification, coarse spacing):
  * Papanastasiou plug flow (bingham_poiseuille_regularized_bingham.yaml) at beta = 2.5, 25, 250 s
    (mu_max / eta_b = 11, 101, 1001), error against the law's own steady profile;
  * the viscous gravity current (gravity_current.yaml) at mu = 1e3 and 1e4 Pa.s to t = 1 s, where
    the explicit and implicit fronts are compared with each other.

Usage (from the repository root, after building):
    /usr/bin/python3 tools/implicit_report.py [--cfsim build/bin/cfsim] [--threads 1] [--out build/implicit]
"""
import argparse
import json
import os
import subprocess
import sys
import time

PLUG = "bingham_poiseuille_regularized_bingham.yaml"
CURRENT = "gravity_current.yaml"


def run(cfsim, scene, out, threads, sets):
    cmd = [cfsim, "run", os.path.join("configs", "verification", scene), "-o", out, "-q", "--threads", str(threads),
           "--set", "output.vtk_interval=0"]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def final_velocities(out):
    """Fluid velocities of the last VTK file, ordered by particle id."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    with open(os.path.join(out, "particles.pvd")) as f:
        last = [l for l in f.read().split('file="')[1:]][-1].split('"')[0]
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(out, last))
    r.Update()
    pd = r.GetOutput().GetPointData()
    ids, v, g = (vtk_to_numpy(pd.GetArray(n)) for n in ("id", "velocity", "group"))
    order = ids.argsort()
    return v[order][g[order] == 0]


def error_named(s, name):
    for e in s["errors"]:
        if e["name"] == name:
            return e["value"]
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cfsim", default="build/bin/cfsim")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="build/implicit")
    ap.add_argument("--docs", default="docs")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = []  # (case, stiffness label, mode, summary)
    for beta in [2.5, 25, 250]:
        for mode in ["explicit", "implicit"]:
            print(f"plug flow beta = {beta} s, {mode} ...", file=sys.stderr, flush=True)
            out = os.path.join(args.out, f"plug_beta{beta:g}_{mode}")
            s = run(args.cfsim, PLUG, out, args.threads, [f"materials.paste.beta={beta}", f"sph.viscosity={mode}"])
            rows.append(("Papanastasiou plug flow", f"beta = {beta:g} s (mu_max = {1 + 4 * beta:g} eta_b)", mode, s))
    for mu in [1e3, 1e4]:
        for mode in ["explicit", "implicit"]:
            print(f"gravity current mu = {mu:g} Pa.s, {mode} ...", file=sys.stderr, flush=True)
            out = os.path.join(args.out, f"current_mu{mu:g}_{mode}")
            s = run(args.cfsim, CURRENT, out, args.threads,
                    [f"materials.fluid.viscosity={mu}", f"probes.0.viscosity={mu}", "time.end=1", "probes.0.fit_after=0.5",
                     f"sph.viscosity={mode}"])
            s["_velocities"] = final_velocities(out)
            rows.append(("gravity current to 1 s", f"mu = {mu:g} Pa.s", mode, s))

    lines = ["# Implicit against explicit viscosity", "",
             "Made by `/usr/bin/python3 tools/implicit_report.py --threads %d` on %s with cfsim %s (%d cores, a "
             "machine shared with other work: the ratios are from runs made one after the other in one invocation)." %
             (args.threads, time.strftime("%Y-%m-%d"), rows[0][3]["git_revision"], os.cpu_count()), "",
             "![wall time](implicit_viscosity.png)", "",
             "| case | stiffness | mode | steps | dt min (s) | wall s | CG iterations mean / max | error | explicit/implicit wall |",
             "|---|---|---|---|---|---|---|---|---|"]
    by_key = {}
    for case, stiff, mode, s in rows:
        by_key[(case, stiff, mode)] = s
    for case, stiff, mode, s in rows:
        iv = s.get("implicit_viscosity")
        its = f"{iv['linear_iterations_mean']:.1f} / {iv['linear_iterations_max']}" if iv else "—"
        if case.startswith("Papanastasiou"):
            err = f"{error_named(s, 'profile_vs_law_steady_flow'):.4f} vs the law's steady flow"
        else:
            other = by_key[(case, stiff, "explicit" if mode == "implicit" else "implicit")]
            d = abs(s["metrics"]["front_distance_mm"] - other["metrics"]["front_distance_mm"])
            dv = abs(s["_velocities"] - other["_velocities"]).max() / abs(other["_velocities"]).max()
            err = (f"front {s['metrics']['front_distance_mm']:.3f} mm ({d:.4f} mm from the other mode); "
                   f"max velocity difference {100 * dv:.3f} % of max velocity")
        ratio = ""
        if mode == "implicit":
            ratio = f"{by_key[(case, stiff, 'explicit')]['wall_s'] / s['wall_s']:.1f}"
        lines.append(f"| {case} | {stiff} | {mode} | {s['steps']} | {s['dt_min_s']:.3g} | {s['wall_s']:.2f} | {its} | {err} | {ratio} |")
    solver = next(s["implicit_viscosity"] for _, _, mode, s in rows if mode == "implicit")
    lines += ["", "The implicit step is the acoustic one (`dt_limiter_steps` has no `viscous` entry); the explicit one "
              f"is 0.125 H^2 rho / mu_max. The solve: {solver['method']}, tolerance {solver['tolerance']:g} relative "
              "to the right-hand side, one Picard iteration (mu lagged from the corrector).", ""]
    os.makedirs(args.docs, exist_ok=True)
    md = os.path.join(args.docs, "implicit_viscosity.md")
    with open(md, "w") as f:
        f.write("\n".join(lines))

    fig, ax = plt.subplots(figsize=(8, 4.5))
    labels = [f"{case.split()[0]} {stiff.split(' (')[0]}" for case, stiff, mode, _ in rows if mode == "implicit"]
    exp_w = [s["wall_s"] for _, _, mode, s in rows if mode == "explicit"]
    imp_w = [s["wall_s"] for _, _, mode, s in rows if mode == "implicit"]
    x = range(len(labels))
    ax.bar([i - 0.2 for i in x], exp_w, 0.4, label="explicit")
    ax.bar([i + 0.2 for i in x], imp_w, 0.4, label="implicit")
    ax.set_yscale("log")
    ax.set_xticks(list(x))
    ax.set_xticklabels(labels, rotation=20, fontsize=8)
    ax.set_ylabel("wall time (s), %d thread(s)" % args.threads)
    ax.set_title("cfsim SPH: implicit against explicit viscosity")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.docs, "implicit_viscosity.png"), dpi=120)
    print(f"wrote {md}", file=sys.stderr)


if __name__ == "__main__":
    main()
