#!/usr/bin/python3
"""Runs every SPH verification scene at three or more resolutions and writes the error-against-
run-time report: docs/verification.md (tables: resolution, particles, steps, wall s, error,
observed order) and docs/verification_error_vs_time.png.

Usage (from the repository root, after building):
    /usr/bin/python3 tools/verification_report.py [--cfsim build/bin/cfsim] [--threads 1]
                                                  [--out build/verification] [--only NAME ...]
Needs Debian's python3-matplotlib (tools/install_deps.sh installs it).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

# name: (scene file, metric used as the error, its description, spacings coarse -> fine)
CASES = {
    "still_water_2d": ("still_water.yaml", "pressure_error",
                       "RMS of p - rho0 g depth over rho0 g H (mean over t >= 0.5 s)", [0.02, 0.01, 0.005]),
    "still_water_3d": ("still_water_3d.yaml", "pressure_error",
                       "RMS of p - rho0 g depth over rho0 g H (mean over t >= 0.3 s)", [0.025, 0.0167, 0.0125]),
    "poiseuille_newtonian": ("poiseuille.yaml", "profile_error",
                             "RMS of u - u_series(t) over u_max, max over t = 0.0225..1 s", [1e-4, 5e-5, 2.5e-5]),
    "bingham_poiseuille_bingham": ("bingham_poiseuille_bingham.yaml", "profile_error_vs_law",
                                   "RMS of u - u_law over u_plug, steady (t >= 1 s)", [0.01, 0.005, 0.0025]),
    "bingham_poiseuille_regularized_bingham": ("bingham_poiseuille_regularized_bingham.yaml", "profile_error_vs_law",
                                               "RMS of u - u_law over u_plug, steady (t >= 1 s)", [0.01, 0.005, 0.0025]),
    "bingham_poiseuille_bi_viscosity": ("bingham_poiseuille_bi_viscosity.yaml", "profile_error_vs_law",
                                        "RMS of u - u_law over u_plug, steady (t >= 1 s)", [0.01, 0.005, 0.0025]),
    "slip_channel": ("slip_channel.yaml", "profile_error",
                     "RMS of u - (u_slip + parabola) over u_slip + u_max, Murata slip walls, max over t >= 2 s",
                     [1e-4, 5e-5, 2.5e-5]),
    "dam_break": ("dam_break.yaml", "front_error_T2",
                  "(Z - Z_MartinMoyce) / Z_MartinMoyce at T = 2", [0.04, 0.02, 0.01]),
}
# The Bingham cases also report the error against the ideal plug flow, whose regularisation part
# depends on the law's parameter; this sweep shows it (coarse resolution).
REGULARISATION_SWEEP = [
    ("bingham_poiseuille_regularized_bingham.yaml", "materials.paste.beta", [1.0, 2.5, 5.0], "beta (s)"),
    ("bingham_poiseuille_bingham.yaml", "materials.paste.epsilon", [1.0, 0.4, 0.2], "epsilon (1/s)"),
    ("bingham_poiseuille_bi_viscosity.yaml", "materials.paste.viscosity_ratio", [5, 11, 21], "mu_y / eta_b"),
]


def run(cfsim, scene, out, threads, sets):
    cmd = [cfsim, "run", os.path.join("configs", "verification", scene), "-o", out, "-q", "--threads", str(threads),
           "--set", "output.vtk_interval=0"]
    for s in sets:
        cmd += ["--set", s]
    t0 = time.time()
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    s["_elapsed"] = time.time() - t0
    return s


def order(e1, e2, h1, h2):
    if e1 is None or e2 is None or e1 <= 0 or e2 <= 0:
        return None
    return math.log(e1 / e2) / math.log(h1 / h2)


def fmt(v, spec=".3g"):
    return "—" if v is None else format(v, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cfsim", default="build/bin/cfsim")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="build/verification")
    ap.add_argument("--docs", default="docs")
    ap.add_argument("--only", nargs="*", help="case names to run (default: all)")
    args = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    results = {}
    for name, (scene, metric, desc, spacings) in CASES.items():
        if args.only and name not in args.only:
            continue
        rows = []
        for dx in spacings:
            out = os.path.join(args.out, f"{name}_dx{dx:g}")
            print(f"{name}: spacing {dx:g} ...", file=sys.stderr, flush=True)
            s = run(args.cfsim, scene, out, args.threads, [f"sph.spacing={dx}"])
            rows.append({"dx": dx, "particles": s["particles"]["total"], "fluid": s["particles"]["fluid"],
                         "steps": s["steps"], "wall": s["wall_s"], "error": s["metrics"].get(metric),
                         "psps": s["particle_steps_per_second"], "metrics": s["metrics"]})
        results[name] = (scene, metric, desc, rows)

    sweep = []
    for scene, key, values, label in REGULARISATION_SWEEP:
        if args.only and not any(scene.startswith(n) or n in scene for n in args.only):
            continue
        for v in values:
            out = os.path.join(args.out, f"sweep_{os.path.splitext(scene)[0]}_{v:g}")
            s = run(args.cfsim, scene, out, args.threads, [f"{key}={v}"])
            m = s["metrics"]
            sweep.append((scene, label, v, m["profile_error"], m["profile_error_vs_law"], m["profile_law_centre_velocity"],
                          s["steps"], s["wall_s"]))

    os.makedirs(args.docs, exist_ok=True)
    png = os.path.join(args.docs, "verification_error_vs_time.png")
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for name, (_, _, _, rows) in results.items():
        pts = [(r["wall"], abs(r["error"])) for r in rows if r["error"] is not None]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=name)
    ax.set_xlabel("wall time (s), %d thread(s)" % args.threads)
    ax.set_ylabel("error (norm per scene, see docs/verification.md)")
    ax.set_title("cfsim SPH verification: error against run time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)

    lines = ["# Verification: error against run time", "",
             "Made by `/usr/bin/python3 tools/verification_report.py --threads %d` on %s (%d cores); "
             "wall times are from each run's summary.json. Coarsest resolution of each scene runs in the test "
             "suite (`ctest -L verification`), the finer ones are `slow`." % (args.threads, time.strftime("%Y-%m-%d"),
                                                                             os.cpu_count()), "",
             "![error against wall time](verification_error_vs_time.png)", "",
             "## Tolerances of the test suite (coarsest resolution) and why", "",
             "* Still water 2D, 25 x 25 particles: density within 1 % of the hydrostatic Tait density (the issue's bound); "
             "pressure RMS error < 1.25 % of rho0 g H; surface drift < 0.01 spacing. 3D, 8 x 8 x 12: density < 1 %, "
             "pressure < 1.8 %, drift < 0.02 spacing. Fluid and wall particles start hydrostatic.",
             "* Newtonian Poiseuille, 10 across: < 2 % at every listed time (second-order scheme: 1.4 % measured).",
             "* Bingham plug flow, 10 across, mu_max = 11 eta_b: < 11 % against the law's own steady flow "
             "(discretisation alone, 8.5 % measured, order ~1.5) and < 12 % against the ideal plug flow.",
             "* Murata slip channel, 10 across (tests/verification/test_murata_slip.cpp): slip velocity within 3 % of "
             "the scale u_slip + u_max of u_slip = (tau_w - tau_sy)/eta_s (2.2 % measured), profile RMS < 3.3 % (2.5 %); below tau_sy the "
             "residual slip < 6 % of u_max (4.5 %; the mirrored no-slip wall has 1.4 %); free slip: mean velocity F t "
             "within 0.5 % (-0.03 %); no slip and Murata: mean within 3.5 % and 4 % of the analytic means (+2.4 %, "
             "+2.9 %). First order: the first fluid layer's viscous coupling lacks the pairs across the free-slip wall.",
             "* Dam break, dx = 0.02: front within 20 % of Martin & Moyce at T = 1, 2, 3 (SPH runs ahead of the "
             "experiment by 5-15 % in every code; the experiment's gate opened in finite time).",
             "Each bound is about 1.3x the measured value: a regression or a loss of convergence fails.", "",
             "Reading the plot: the dam break's error is against the experiment, which is not the converged SPH "
             "solution (finite gate opening, rough bed): it need not fall with resolution; its self-convergence "
             "(|Z_h - Z_h/2|) is in its own table below.", ""]
    for name, (scene, metric, desc, rows) in results.items():
        lines += [f"## {name} (`configs/verification/{scene}`)", "", f"Error: `{metric}` = {desc}.", "",
                  "| spacing (m) | particles (fluid) | steps | wall s | particle-steps/s | error | observed order |",
                  "|---|---|---|---|---|---|---|"]
        for k, r in enumerate(rows):
            p = None if k == 0 else order(abs(rows[k - 1]["error"] or 0), abs(r["error"] or 0), rows[k - 1]["dx"], r["dx"])
            lines.append(f"| {r['dx']:g} | {r['particles']} ({r['fluid']}) | {r['steps']} | {r['wall']:.2f} | "
                         f"{r['psps']:.3g} | {fmt(r['error'], '.4g')} | {fmt(p, '.2f')} |")
        if name == "dam_break":
            lines += ["", "Front Z = x/L at T = 1, 2, 3 (Martin & Moyce: 1.33, 2.30, 3.64) and self-convergence "
                      "(|Z_h - Z_h/2| at T = 2, and its order):", "",
                      "| spacing (m) | Z(T=1) | Z(T=2) | Z(T=3) | abs(Z_h - Z_h/2) at T=2 | order |", "|---|---|---|---|---|---|"]
            diffs = [abs(rows[k]["metrics"]["front_Z_T2"] - rows[k + 1]["metrics"]["front_Z_T2"]) for k in range(len(rows) - 1)]
            for k, r in enumerate(rows):
                m = r["metrics"]
                d = diffs[k] if k < len(diffs) else None
                p = order(diffs[k - 1], diffs[k], rows[k - 1]["dx"], r["dx"]) if 0 < k < len(diffs) else None
                lines.append(f"| {r['dx']:g} | {m['front_Z_T1']:.3f} | {m['front_Z_T2']:.3f} | {m['front_Z_T3']:.3f} | "
                             f"{fmt(d)} | {fmt(p, '.2f')} |")
        if name == "slip_channel":
            lines += ["", "Slip velocity (mean of u - parabola over the fluid, averaged over t >= 2 s; exact "
                      f"{rows[0]['metrics']['profile_slip_velocity_exact']:.4g} m/s) and its modulation by the wall "
                      "lattice (max - min over that window): " +
                      ", ".join(f"{r['metrics']['profile_slip_velocity']:.5g} m/s ({r['metrics']['profile_slip_velocity_spread']:.2g}) "
                                f"at {r['dx']:g} m" for r in rows) + "."]
        if name.startswith("bingham"):
            lines += ["", "Against the ideal plug flow (discretisation + regularisation): " +
                      ", ".join(f"{r['metrics']['profile_error']:.4f} at {r['dx']:g} m" for r in rows) + "."]
        lines.append("")
    if sweep:
        lines += ["## Bingham plug flow: dependence on the regularisation parameter (spacing 0.01 m)", "",
                  "| scene | parameter | value | error vs ideal plug | error vs the law's own flow | centre velocity (ideal 0.05) | steps | wall s |",
                  "|---|---|---|---|---|---|---|---|"]
        for scene, label, v, e_ideal, e_law, uc, steps, wall in sweep:
            lines.append(f"| {scene} | {label} | {v:g} | {e_ideal:.4f} | {e_law:.4f} | {uc:.4f} | {steps} | {wall:.2f} |")
        lines.append("")
    md = os.path.join(args.docs, "verification.md")
    with open(md, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {md} and {png}", file=sys.stderr)


if __name__ == "__main__":
    main()
