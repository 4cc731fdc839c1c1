#!/usr/bin/python3
"""Runs the stiff and extreme SPH cases (configs/stability/) and writes their table into
docs/stability.md, between the markers <!-- stability-table:begin --> and <!-- stability-table:end -->
(the text around them is kept): case, parameters, smallest step reached against the acoustic step,
steps, wall time, the case's error and its density error.

Usage (from the repository root, after building):
    /usr/bin/python3 tools/stability_report.py [--cfsim build/bin/cfsim] [--threads 1]
                                               [--out build/stability] [--doc docs/stability.md]
                                               [--compare OTHER_CFSIM]
--compare runs every case with a second build too and adds its conjugate-gradient iterations per
solve beside this build's (the stiff suite's iteration counts against an older solver).
The same cases at the same sizes as tests/verification/test_stability.cpp and
tests/slow/test_stability_sweeps.cpp (all decades of the sweeps here); about 2 minutes on one core.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

BEGIN, END = "<!-- stability-table:begin -->", "<!-- stability-table:end -->"
H_OVER_DX = 1.3
CFL = 0.3


def acoustic_step(dx, c0):
    return CFL * H_OVER_DX * dx / c0


def explicit_viscous_step(dx, rho, mu):
    """Morris et al.'s explicit limit 0.125 H^2 rho / mu, what the implicit solve avoids."""
    return 0.125 * (H_OVER_DX * dx) ** 2 * rho / mu


def plug(law, key, value, mu_max, fmt_param):
    scene = {"papanastasiou": "plug_flow_papanastasiou.yaml", "bi_viscosity": "plug_flow_bi_viscosity.yaml",
             "vgm": "plug_flow_vgm.yaml"}[law]
    return {"case": f"plug flow, {law}", "scene": f"configs/stability/{scene}", "sets": [f"{key}={value}"],
            "params": fmt_param, "dx": 0.01, "c0": 5, "mu_max": mu_max, "rho": 1000,
            "error": "vgm_plug" if law == "vgm" else "plug"}


CASES = (
    [plug("papanastasiou", "materials.paste.beta", b, 10 + 40 * b, f"beta = {b:g} s (mu_max = {10 + 40 * b:.3g} Pa.s)")
     for b in (1, 10, 100, 1e3, 1e4, 1e5)] +
    [plug("bi_viscosity", "materials.paste.viscosity_ratio", r, 10 * r, f"mu_y / eta_b = {r:g} (mu_y = {10 * r:.3g} Pa.s)")
     for r in (10, 100, 1e3, 1e4, 1e5, 1e6)] +
    [plug("vgm", "materials.paste.gamma_dot_f", 40 / mu, mu, f"tau_f / gamma_dot_f = {mu:g} Pa.s (gamma_dot_f = {40 / mu:g} 1/s)")
     for mu in (1e3, 1e4, 1e5, 1e6)] +
    [{"case": "tau0 = 0, Newtonian reference", "scene": "configs/stability/plug_flow_newtonian.yaml", "sets": [],
      "params": "eta = 10 Pa.s", "dx": 0.01, "c0": 5, "error": "parabola"}] +
    [{"case": f"tau0 = 0, {law}", "scene": scene, "sets": ["materials.paste.yield_stress=0", "probes.0.yield_stress=0"] + extra,
      "params": "eta_b = 10 Pa.s", "dx": 0.01, "c0": 5, "error": "parabola"}
     for law, scene, extra in (("papanastasiou", "configs/stability/plug_flow_papanastasiou.yaml", []),
                               ("bi_viscosity", "configs/stability/plug_flow_bi_viscosity.yaml", []),
                               ("bingham (Bercovier-Engelman)", "configs/verification/bingham_poiseuille_bingham.yaml",
                                ["sph.viscosity=implicit", "time.end=1.0"]))] +
    [{"case": "unyielded column", "scene": "configs/stability/yield_column.yaml", "sets": [],
      "params": "tau0 = 5000 Pa = 2.5 rho g H, beta = 1000 s (mu_max = 5e6 Pa.s)", "dx": 0.02, "c0": 15,
      "mu_max": 5e6, "rho": 2000, "error": "creep"},
     {"case": "column, Newtonian at mu_max", "scene": "configs/stability/yield_column.yaml",
      "sets": ["materials.paste.yield_stress=0", "materials.paste.plastic_viscosity=5e6"],
      "params": "mu = 5e6 Pa.s (what the regularisation predicts)", "dx": 0.02, "c0": 15, "mu_max": 5e6, "rho": 2000,
      "error": "creep"},
     {"case": "column, Newtonian at 1 % of mu_max", "scene": "configs/stability/yield_column.yaml",
      "sets": ["materials.paste.yield_stress=0", "materials.paste.plastic_viscosity=5e4"],
      "params": "mu = 5e4 Pa.s (contrast: it creeps)", "dx": 0.02, "c0": 15, "mu_max": 5e4, "rho": 2000, "error": "creep"}] +
    [{"case": f"sound speed {label}", "scene": "configs/stability/still_column.yaml", "sets": [f"sph.sound_speed={c0}"],
      "params": f"c0 = {c0:g} m/s", "dx": 0.025, "c0": c0, "error": "hydrostatic"}
     for label, c0 in (("1x (Morris, delta = 1 %)", 16), ("10x", 160), ("0.3x", 4.8))] +
    [{"case": f"gate at full speed, V = {v:g} m/s", "scene": "configs/stability/gate_push.yaml",
      "sets": [f"boundaries.gate.motion.0.velocity.0={-v}", f"boundaries.gate.motion.0.until={0.1 / v:g}",
               f"time.end={0.1 / v + 0.4:g}"],
      "params": f"impulsive start, pushes 0.1 m; V / c0 = {v / 20:g}", "dx": 0.02, "c0": 20, "gate_speed": v, "error": "gate"}
     for v in (1.0, 0.1)] +
    [{"case": "single isolated particle", "scene": "configs/stability/single_particle.yaml", "sets": [],
      "params": "stiff paste (mu_max = 1e5 Pa.s), implicit, 0.5 s of free fall", "dx": 0.01, "c0": 10, "error": "free_fall"}]
)


def run(cfsim, case, out, threads):
    cmd = [cfsim, "run", case["scene"], "-o", out, "-q", "--threads", str(threads), "--set", "output.vtk_interval=0"]
    for s in case["sets"]:
        cmd += ["--set", s]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def error_of(case, s, out, newtonian_hash):
    m = s["metrics"]
    kind = case["error"]
    if kind == "plug":
        return f"{m['profile_error']:.4f} vs ideal plug, {m['profile_error_vs_law']:.4f} vs the law's steady flow"
    if kind == "vgm_plug":
        return f"plug speed {m['motion_max_speed']:.4f} m/s (ideal 0.05): {abs(m['motion_max_speed'] / 0.05 - 1):.3f}"
    if kind == "parabola":
        same = "" if newtonian_hash is None else (", final state bit-identical to the Newtonian run" if s["state_hash"] == newtonian_hash
                                                  else ", final state DIFFERS from the Newtonian run")
        return f"{m['profile_error']:.4f} vs the parabola{same}"
    if kind == "creep":
        est = case["rho"] * 9.81 * 0.2 ** 2 * 2.0 / case["mu_max"] / case["dx"]
        return (f"moved <= {m['motion_displacement_bound_spacings']:.3g} dx (front {m['motion_max_x_change_spacings']:.3g} dx, "
                f"top {m['motion_max_y_change_spacings']:.3g} dx) over 0.1-2.1 s; estimate rho g H^2 t / mu = {est:.3g} dx")
    if kind == "hydrostatic":
        return f"pressure {m['pressure_error']:.4f} of rho0 g H; g L / c0^2 = {9.81 * 0.2375 / case['c0'] ** 2:.3g}"
    if kind == "gate":
        v, closest = case["gate_speed"], float("inf")
        with open(os.path.join(out, "motion.csv")) as f:
            for row in csv.DictReader(f):
                t = float(row["t"])
                closest = min(closest, (0.31 - v * min(t, 0.1 / v) - float(row["max_x"])) / case["dx"])
        return f"closest fluid to the gate's first layer: {closest:.2f} dx (none passes)" if closest > 0 else \
            f"a fluid particle reached the gate ({closest:.2f} dx)"
    if kind == "free_fall":
        return f"{m['motion_free_fall_error']:.2g} of g t^2 / 2"
    raise ValueError(kind)


def cg_iterations(s):
    iv = s.get("implicit_viscosity")
    return "—" if iv is None else f"{iv['linear_iterations_mean']:.1f} / {iv['linear_iterations_max']}"


def compared_revision(cfsim):
    out = subprocess.run([cfsim, "--version"], capture_output=True, text=True).stdout.strip()
    return out.split("(")[-1].rstrip(")") if "(" in out else out


def density_of(s):
    """The scene's largest |rho/rho0 - 1| (motion or hydrostatic probe); the verification scene has neither."""
    m = s["metrics"]
    d = m.get("motion_max_density_deviation", m.get("max_density_deviation"))
    return "—" if d is None else f"{d:.3g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cfsim", default="build/bin/cfsim")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="build/stability")
    ap.add_argument("--doc", default="docs/stability.md")
    ap.add_argument("--compare", help="a second cfsim build whose CG iterations are listed beside this one's")
    args = ap.parse_args()
    with open(args.doc) as f:
        doc = f.read()
    if BEGIN not in doc or END not in doc:
        sys.exit(f"{args.doc} lacks the markers {BEGIN} and {END}")

    # The binary records the revision it was built from; the scenes and this script are read from the tree.
    tree = subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"], capture_output=True, text=True).stdout.strip()
    rows, newtonian_hash = [], None
    for k, case in enumerate(CASES):
        out = os.path.join(args.out, f"case{k:02d}")
        print(f"{case['case']}: {case['params']} ...", file=sys.stderr, flush=True)
        s = run(args.cfsim, case, out, args.threads)
        if case["case"] == "tau0 = 0, Newtonian reference":
            newtonian_hash = s["state_hash"]
        dt_ac = acoustic_step(case["dx"], case["c0"])
        explicit = f"{explicit_viscous_step(case['dx'], case['rho'], case['mu_max']):.2g}" if "mu_max" in case else "—"
        reached = "yes" if s["status"] == "completed" and abs(s["simulated_time_s"] - next(
            p["value"] for p in s["parameters"] if p["key"] == "time.end")) < 1e-9 else "NO: " + s["status"]
        iterations = cg_iterations(s)
        if args.compare:
            iterations += f" ({cg_iterations(run(args.compare, case, out + '_compare', args.threads))})"
        rows.append(f"| {case['case']} | {case['params']} | {s['dt_min_s']:.3g} | {s['dt_min_s'] / dt_ac:.2f} | {explicit} | "
                    f"{s['steps']} | {s['wall_s']:.2f} | {iterations} | {error_of(case, s, out, newtonian_hash)} | "
                    f"{density_of(s)} | {reached} | {'; '.join(s['warnings']).replace('|', chr(92) + '|') or '—'} |")

    # An empty region must be refused, not run.
    scene = "configs/stability/single_particle.yaml"
    proc = subprocess.run([args.cfsim, "validate", scene, "--set", "regions.0.box.max.0=0.004"], capture_output=True, text=True)
    message = proc.stderr.strip().replace("|", "\\|")
    rows.append(f"| empty region | `--set regions.0.box.max.0=0.004` on `{scene}` | — | — | — | — | — | — | exit {proc.returncode}: "
                f"`{message}` | — | refused | — |")

    table = [f"Made by `/usr/bin/python3 tools/stability_report.py --threads {args.threads}` on {time.strftime('%Y-%m-%d %H:%M')} "
             f"UTC (cfsim built from git {s['git_revision']}, scenes from git {tree or 'unknown'}), {os.cpu_count()} cores "
             "shared with other jobs: wall times are noisy "
             "(from each run's summary.json)." + (f" In brackets: the CG iterations of `{args.compare}` "
                                                  f"(built from git {compared_revision(args.compare)})." if args.compare else ""), "",
             "| case | parameters | smallest step (s) | / acoustic step at rest | explicit viscous step would be (s) | steps | "
             "wall s | CG iterations per solve, mean / max | error | max abs(rho/rho0 - 1) | reached end time | warnings |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"] + rows
    start, end = doc.index(BEGIN) + len(BEGIN), doc.index(END)
    with open(args.doc, "w") as f:
        f.write(doc[:start] + "\n" + "\n".join(table) + "\n" + doc[end:])
    print(f"wrote {args.doc}", file=sys.stderr)


if __name__ == "__main__":
    main()
