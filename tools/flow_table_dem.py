#!/usr/bin/env python3
"""Runs the DEM flow-table scene of one mortar series (configs/flow_table/dem_series<N>.yaml), optionally
with another rolling resistance or with the parallel-bond values of Tables 4.2/4.3 multiplied by
one unit factor, and prints the spread.

The factor multiplies every bond stiffness and strength together (k_n0, k_s0, the standing-time
growth dk_n, dk_s, sigma_c, tau_c): one reading of the tables' units (taken as SI, the bond is negligible); the
first calibration in docs/calibration_dem.md varied it. The scenes carry factor 1 (the tables as
SI) and the calibrated rolling resistance. Usage:

  tools/flow_table_dem.py --series 1 [--factor 1] [--rolling 0.1] [--friction 0.2] [--quick] [--threads 1] --out DIR

--rolling MU_R gives the mortar and every wall that rolling resistance coefficient (the same on
all; combined by the minimum); --rolling 0 is the linear contact without rolling resistance, with
forces identical to the `linear` law's.
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# Table 4.2 (k_n0, k_s0, sigma_c, tau_c) of the dissertation; Table 4.3's stiffness growth comes from the
# series' preset, scaled by the same factor.
# The walls of the flow-table scenes (dem.walls).
WALLS = ["table", "cone", "fence", "collar"]
BOND = {"normal_stiffness": 5500.0, "shear_stiffness": 600.0, "tensile_strength": 550.0, "shear_strength": 22.0}


def bond_sets(factor):
    sets = [f"dem.contacts.0.{k}={v * factor:.10g}" for k, v in BOND.items()]
    return sets + [f"dem.standing_time.bond_stiffness_growth_scale={factor:.10g}"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--series", type=int, choices=[1, 2, 3, 4], required=True)
    ap.add_argument("--factor", type=float, default=1.0, help="unit factor on the bond stiffnesses and strengths (default 1: as SI)")
    ap.add_argument("--friction", type=float, help="particle friction (Table 4.1: 0.2)")
    ap.add_argument("--rolling", type=float, help="rolling resistance coefficient mu_r (law linear_rolling)")
    ap.add_argument("--quick", action="store_true", help="the scene's quick variant")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", required=True)
    ap.add_argument("--cfsim", default=os.path.join(ROOT, "build", "bin", "cfsim"))
    ap.add_argument("--set", action="append", default=[], help="further KEY.PATH=VALUE")
    a = ap.parse_args()
    scene = os.path.join(ROOT, "configs", "flow_table", f"dem_series{a.series}.yaml")
    cmd = [a.cfsim, "run", scene, "-o", a.out, "-q", "--threads", str(a.threads)]
    if a.quick:
        cmd += ["--variant", "quick"]
    sets = bond_sets(a.factor) + a.set
    if a.friction is not None:
        sets.append(f"materials.mortar.friction={a.friction:g}")
    if a.rolling is not None:
        for entity in ["materials.mortar"] + [f"dem.walls.{w}" for w in WALLS]:
            sets.append(f"{entity}.rolling_friction={a.rolling:g}")
    for s in sets:
        cmd += ["--set", s]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    summary = json.load(open(os.path.join(a.out, "summary.json")))
    m = summary["metrics"]
    print(json.dumps({"series": a.series, "factor": a.factor, "friction": a.friction, "rolling": a.rolling, "quick": a.quick, "status": summary["status"],
                      "ended_by": summary.get("ended_by"), "particles": summary["particles"]["total"],
                      "spread_mm": m.get("spread_mm"), "spread_stopped": m.get("spread_stopped"),
                      "spread_stop_time_s": m.get("spread_stop_time_s"), "steps": summary["steps"],
                      "simulated_time_s": summary["simulated_time_s"], "wall_s": summary["wall_s"]}))
    return rc


if __name__ == "__main__":
    sys.exit(main())
