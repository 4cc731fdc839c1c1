#!/usr/bin/python3
"""Splits the still-water pressure error into its time-mean part and its oscillating part.

The hydrostatic probe reports, per sample, the RMS over the fluid particles of
(p - rho0 g (z_surface - z)) / (rho0 g H), and its metric `pressure_error` is the mean of that over
t >= settle. This tool runs configs/verification/still_water.yaml at several spacings, reads every
particle's pressure from the VTK frames at t >= settle, and splits the deviation
dev_i(t) = (p_i - rho0 g (z_surface(t) - z_i)) / (rho0 g H(t)) (the probe's definitions) into
  * the time-mean part: the RMS over particles of the time mean of dev_i (a steady error of the
    discretisation: the pressure field the column settles to), and
  * the oscillating part: the RMS over particles and frames of dev_i - mean_t(dev_i) (pressure
    waves still sloshing at t >= settle),
whose squares add to the square of the total RMS over particles and frames.

Usage (from the repository root, after building):
    /usr/bin/python3 tools/still_water_error_parts.py [--cfsim build/bin/cfsim] [--threads 2] [--out DIR]
        [--json docs/still_water_error.json] [--doc docs/still_water_error.md]
runs CASES (the scene as it is at three spacings; the same with three times the artificial
viscosity; the scene run to 6 s and measured over 4-6 s), writes the figures to the JSON file and
the report, made from them, to the doc.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy

SCENE = "configs/verification/still_water.yaml"
# (label, spacings, --set values, time.end, start of the window)
CASES = [
    ("as the scene is (alpha = 0.1), t >= 0.5 s", [0.02, 0.01, 0.005], [], 2.0, 0.5),
    ("alpha = 0.3, t >= 0.5 s", [0.02, 0.01, 0.005], ["sph.artificial_viscosity=0.3"], 2.0, 0.5),
    ("alpha = 0.1, run to 6 s, 4 s <= t <= 6 s", [0.02, 0.01], [], 6.0, 4.0),
    ("density diffusion delta = 0.1, 4 s <= t <= 6 s", [0.02, 0.01], ["sph.density_diffusion=0.1"], 6.0, 4.0),
]


def frames(run_dir, settle):
    for ds in ET.parse(os.path.join(run_dir, "particles.pvd")).getroot().iter("DataSet"):
        t = float(ds.get("timestep"))
        if t < settle:
            continue
        reader = vtk.vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(run_dir, ds.get("file")))
        reader.Update()
        out = reader.GetOutput()
        data = out.GetPointData()
        yield (t, vtk_to_numpy(out.GetPoints().GetData())[:, 1], vtk_to_numpy(data.GetArray("pressure")),
               vtk_to_numpy(data.GetArray("group")), vtk_to_numpy(data.GetArray("id")))


def parts(run_dir, dx, rho0=1000.0, g=9.81, settle=0.5):
    sums, sums2, counts = {}, {}, {}
    probe_rms = []
    for _, y, p, group, ids in frames(run_dir, settle):
        fluid = group == 0
        yf, pf, idf = y[fluid], p[fluid], ids[fluid]
        surface = yf.max() + 0.5 * dx
        depth = surface - yf.min() + 0.5 * dx
        dev = (pf - rho0 * g * (surface - yf)) / (rho0 * g * depth)
        probe_rms.append(math.sqrt(float((dev * dev).mean())))
        for i, d in zip(idf.tolist(), dev.tolist()):
            sums[i] = sums.get(i, 0.0) + d
            sums2[i] = sums2.get(i, 0.0) + d * d
            counts[i] = counts.get(i, 0) + 1
    n = sum(counts.values())
    total = math.sqrt(sum(sums2.values()) / n)
    mean_part = math.sqrt(sum(counts[i] * (sums[i] / counts[i]) ** 2 for i in sums) / n)
    oscillating = math.sqrt(max(total * total - mean_part * mean_part, 0.0))
    return {"frames": len(probe_rms), "probe_pressure_error": sum(probe_rms) / len(probe_rms), "total_rms": total,
            "time_mean_part": mean_part, "oscillating_part": oscillating, "depth": depth}


def run_case(a, out, label, spacings, sets, end, settle):
    results = []
    for dx in spacings:
        run_dir = os.path.join(out, f"{len(sets)}_{end:g}_dx{dx:g}")
        cmd = [a.cfsim, "run", SCENE, "-o", run_dir, "-q", "--threads", str(a.threads), "--set", f"sph.spacing={dx}",
               "--set", f"output.vtk_interval={a.interval}", "--set", f"time.end={end}"]
        for s in sets:
            cmd += ["--set", s]
        res = subprocess.run(cmd, capture_output=True, text=True)
        if res.returncode != 0:
            sys.exit(f"{' '.join(cmd)}: exit {res.returncode}: {res.stderr.strip()[-300:]}")
        summary = json.load(open(os.path.join(run_dir, "summary.json")))
        r = {"case": label, "spacing": dx, "sets": sets, "end": end, "window_start": settle, **parts(run_dir, dx, settle=settle),
             "max_density_error": summary["metrics"]["max_density_error"],
             "sound_speed": next(v["value"] for v in summary["parameters"] if v["key"] == "sph.sound_speed")}
        results.append(r)
        print(f"{label}: dx {dx:<6g} probe {r['probe_pressure_error']:.4f}  total {r['total_rms']:.4f}  "
              f"time-mean {r['time_mean_part']:.4f}  oscillating {r['oscillating_part']:.4f}  ({r['frames']} frames)", flush=True)
    return results


def write_doc(path, results):
    def row(r):
        return (f"| {r['case']} | {r['spacing']:g} | {r['probe_pressure_error']:.4f} | {r['total_rms']:.4f} | "
                f"{r['time_mean_part']:.4f} | {r['oscillating_part']:.4f} | {r['max_density_error']:.4f} |")
    by = {(r["case"], r["spacing"]): r for r in results}
    base, damped, late, diffused = (c[0] for c in CASES)
    lines = [
        "# Still water 2D: the pressure error's parts",
        "",
        "Made by `/usr/bin/python3 tools/still_water_error_parts.py --json docs/still_water_error.json "
        "--doc docs/still_water_error.md` (figures in `docs/still_water_error.json`).",
        "",
        "The still-water pressure error of weakly compressible SPH grows as the spacing shrinks "
        "(docs/verification.md). Each particle's deviation from the hydrostatic pressure, "
        "dev = (p - rho0 g (z_surface - z)) / (rho0 g H), is split over the window into its time mean "
        "(a steady error of the pressure field) and what oscillates about it; the squares of the two "
        "parts add to the square of the total RMS over particles and frames. `probe` is the "
        "hydrostatic probe's `pressure_error` over the same frames; `max density error` is its largest "
        "|rho/rho_hydrostatic - 1| over the run.",
        "",
        "| case | spacing (m) | probe | total RMS | time-mean part | oscillating part | max density error |",
        "|---|---|---|---|---|---|---|",
    ] + [row(r) for r in results] + [""]
    b1, b2 = by[(base, 0.02)], by[(base, 0.01)]
    d1, d2 = by[(damped, 0.02)], by[(damped, 0.01)]
    l1, l2 = by[(late, 0.02)], by[(late, 0.01)]
    f1, f2 = by[(diffused, 0.02)], by[(diffused, 0.01)]
    lines += [
        "What the figures show:",
        "",
        f"* Over 0.5-2 s both parts grow with refinement (time-mean {b1['time_mean_part']:.4f} to "
        f"{b2['time_mean_part']:.4f}, oscillating {b1['oscillating_part']:.4f} to {b2['oscillating_part']:.4f} "
        "from 0.02 to 0.01 m): the column has not come to rest by t = 0.5 s, and the artificial viscosity, "
        "whose kinematic viscosity scales with alpha c0 H, damps less at a finer spacing.",
        f"* Three times the artificial viscosity brings the total RMS at 0.02 and 0.01 m to "
        f"{d1['total_rms']:.4f} and {d2['total_rms']:.4f}: most of the error there is motion left undamped.",
        f"* Run to 6 s, the oscillating part has decayed ({l1['oscillating_part']:.4f} at 0.02 m, "
        f"{l2['oscillating_part']:.4f} at 0.01 m) but the time-mean part has grown to {l1['time_mean_part']:.4f} "
        f"and {l2['time_mean_part']:.4f}, at both spacings: a steady error that builds up in time, a defect "
        "rather than a resolution effect. The density stays within "
        f"{max(l1['max_density_error'], l2['max_density_error']):.2%} of the hydrostatic one, but through the "
        f"equation of state a density error d rho/rho0 is a pressure error c0^2 d rho, here about "
        f"{l2['sound_speed'] ** 2 / (9.81 * l2['depth']):.0f} d rho/rho0 in units of rho0 g H: small density noise is a "
        "large pressure scatter. Whether it is the density noise of the continuity equation "
        "(which density diffusion removes: Molteni & Colagrossi 2009; Antuono et al. 2010) or a drift at "
        "the walls, the last two rows answer.",
        f"* With density diffusion (`sph.density_diffusion: 0.1`, the hydrostatic density difference taken "
        f"out as Fourtakas et al. 2019 do) the error over 4-6 s is {f1['total_rms']:.4f} and {f2['total_rms']:.4f} "
        f"instead of {l1['total_rms']:.4f} and {l2['total_rms']:.4f}, and it no longer changes with the spacing: "
        "the build-up was density noise. What is left is steady; the implicit-pressure solver, with no "
        "equation of state, is the other side of the comparison.",
        "",
    ]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cfsim", default="build/bin/cfsim")
    ap.add_argument("--interval", type=float, default=0.02, help="VTK frame interval, s")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--out")
    ap.add_argument("--json")
    ap.add_argument("--doc")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="still_water_parts_")
    results = []
    for case in CASES:
        results += run_case(a, out, *case)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    if a.doc:
        write_doc(a.doc, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
