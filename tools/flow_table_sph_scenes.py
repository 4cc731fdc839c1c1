#!/usr/bin/python3
"""Writes the SPH flow-table scenes of configs/flow_table/ (dissertation §3.3; Tables 3.1, 5.1):
mortars No.5-7, each with the vgm law and with regularized Bingham, on a table with Murata's slip
resistance, the JIS R 5201 cone lifted without jolting.

    tools/flow_table_sph_scenes.py [--out configs/flow_table] [--spacing 0.005]

It also prints, for each scene, the spread that Roussel & Coussot (2005, J. Rheol. 49, 705) give in
the spread regime for the law's yield stress, R = (225 rho g Omega^2 / (128 pi^2 tau_y))^(1/5); the
same numbers are written to configs/flow_table/roussel_coussot.csv, which the family reads.
"""
import argparse
import math
import os

from lflow_scenes import MORTARS as LFLOW_MORTARS

# The L-flow's mortars (W/C, density, Bingham's tau0 and eta_b), with Table 3.1's spreads and the
# vgm presets' C_w1, phi and theta_f (Table 5.1) for the failure stress at the cone's base.
MORTARS = {
    5: dict(LFLOW_MORTARS[5], spread=168, c_w1=400, phi=0.157, theta_f=0.284),
    6: dict(LFLOW_MORTARS[6], spread=205, c_w1=150, phi=0.054, theta_f=0.121),
    7: dict(LFLOW_MORTARS[7], spread=208, c_w1=90, phi=0.030, theta_f=0.062),
}
# JIS R 5201 cone (the source's Fig. 3.3 is missing): 100 mm across at the table, 70 mm at the top, 60 mm high.
BASE_R, TOP_R, HEIGHT = 0.05, 0.035, 0.06


def cone_volume():
    return math.pi * HEIGHT / 3 * (BASE_R ** 2 + BASE_R * TOP_R + TOP_R ** 2)


def yield_stress(series, law):
    """The stress that holds the spread: Bingham's tau0; for vgm its failure stress (5-24) at the cone's
    base, sigma_n = rho g H (before any shearing has lowered theta)."""
    m = MORTARS[series]
    if law == "bingham":
        return m["tau0"]
    return m["density"] * 9.81 * HEIGHT * math.tan(m["theta_f"] + m["phi"]) + m["c_w1"]


def roussel_coussot_spread_mm(series, law):
    m = MORTARS[series]
    omega = cone_volume()
    r = (225 * m["density"] * 9.81 * omega ** 2 / (128 * math.pi ** 2 * yield_stress(series, law))) ** 0.2
    return 2000 * r


def scene(series, law, a):
    m = MORTARS[series]
    dx = a.spacing
    if law == "bingham":
        material = (f"{{law: regularized_bingham, density: {m['density']}, yield_stress: {m['tau0']}, "
                    f"plastic_viscosity: {m['eta_b']}, beta: \"{a.beta:g} s\"}}")
        what = f"regularized Bingham (Table 5.1: tau0 {m['tau0']} Pa, eta_b {m['eta_b']} Pa.s; beta {a.beta:g} s as in the L-flow)"
    else:
        material = f"{{law: vgm, density: {m['density']}, preset: mortar_no{series}}}"
        what = "the vgm law (Table 5.1 preset)"
    shell = 3 * dx
    L = []
    w = L.append
    w("# Flow-table test (JIS R 5201 mortar flow, no jolting; dissertation 3.3) in 3D SPH:")
    w(f"# mortar No.{series} (W/C {m['wc']}, Table 3.1 spread {m['spread']} mm) with {what},")
    w(f"# on a table with Murata's slip resistance (Table 5.1, No.{series}); the cone (moving boundary particles, free")
    w("# slip) is lifted vertically and clears the mortar within 3 s.")
    w("# Written by tools/flow_table_sph_scenes.py; change a value there, not here.")
    w("# GEOMETRY RECONSTRUCTED (from JIS R 5201; the source's Fig. 3.3 is missing): truncated cone, inner diameter")
    w("# 100 mm at the table (z = 0), 70 mm at the top, 60 mm high (0.344 L), centred at x = y = 0. The cone")
    w("# wall is three spacings thick, from z = 0 to z = 60 mm (regions.1: the cone of 50 mm + 3 dx at the base")
    w("# less the mortar's cone). It rises at 30 mm/s for 3 s (90 mm): its rim clears the mortar's top (60 mm)")
    w("# after 2 s. The table (the source's is 500 mm across) is a square of 2 x 0.15 m: a mortar particle that")
    w("# left it would stop the run (domain).")
    w("# Spread: the spread probe (as in the DEM scenes: the mean of 4 diameters through the centre over")
    w("# the mortar particles on the table, in a band of one spacing either side; quick: band and gap")
    w("# 10 and 20 mm), which ends the run when the radius changes by less than 5 mm/s over 0.5 s, looked")
    w("# at after the cone has cleared (t >= 3 s); four front probes along +x, -x, +y, -y record the edge.")
    w("# c0 = 16 m/s as in the L-flow scenes (g L / c0^2 = 0.2 %).")
    w("# The cone is a wall without adhesion (`adhesion: false`): where the mortar would part from it, the")
    w("# WCSPH tension is not felt across the pair, so the lifted cone does not carry mortar up with it.")
    w(f"name: flow_table_sph_series{series}_{law}")
    w(f"description: flow table, mortar No.{series}, {law}, SPH 3D, cone lifted in 3 s")
    w("method: sph")
    w("dimension: 3")
    w("domain: {min: [-0.17, -0.17, -0.03], max: [0.17, 0.17, 0.2]}")
    w("gravity: [0, 0, -9.81]")
    w("sph:")
    w(f"  spacing: {dx:g}")
    w("  sound_speed: 16")
    w("  artificial_viscosity: 0.05")
    w("  viscosity: implicit")
    w("materials:")
    w(f"  mortar: {material}")
    w("boundaries:")
    w(f"  table: {{law: murata_slip, preset: mortar_no{series}}}")
    w("  cone: {viscous: free_slip, adhesion: false, motion: [{until: 3, velocity: [0, 0, 0.03]}]}")
    w("regions:")
    w(f"  - {{name: mortar, material: mortar, cone: {{base: [0, 0, 0], axis: [0, 0, 1], height: {HEIGHT:g}, base_radius: {BASE_R:g}, top_radius: {TOP_R:g}}},")
    w("     offset: [0.5, 0.5, 0.5], pressure: hydrostatic}")
    w(f"  - {{name: cone, boundary: cone, cone: {{base: [0, 0, 0], axis: [0, 0, 1], height: {HEIGHT:g}, base_radius: {BASE_R + shell:g}, top_radius: {TOP_R + shell:g}}},")
    w(f"     minus: [{{cone: {{base: [0, 0, 0], axis: [0, 0, 1], height: {HEIGHT:g}, base_radius: {BASE_R:g}, top_radius: {TOP_R:g}}}}}], offset: [0.5, 0.5, 0.5]}}")
    w("  - {name: table, boundary: table, walls: {min: [-0.15, -0.15, 0], max: [0.15, 0.15, 0.1], sides: [z-]}, offset: [0.5, 0.5, 0.5]}")
    w("time: {end: 10}")
    w("output: {vtk_interval: 0.25, probe_interval: 0.05, checkpoint_interval: \"10 min\"}")
    w("probes:")
    w("  # The spread (the DEM flow table's probe: 4 diameters through the centre, cut at the first gap of")
    w("  # 10 mm, 20 mm in quick) ends the run when its radius changes by < 5 mm/s over 0.5 s, from 3 s on.")
    w("  - {type: spread, name: spread, table: 0, centre: [0, 0], after: 3}")
    w("  - {type: front, name: front_px, axis: x, origin: 0, print_interval: 0.25}")
    w("  - {type: front, name: front_mx, axis: -x, origin: 0}")
    w("  - {type: front, name: front_py, axis: y, origin: 0}")
    w("  - {type: front, name: front_my, axis: -y, origin: 0}")
    if law == "vgm":
        w("  - {type: field_means, name: vgm_means, fields: [tau_f_star, eta_t], min_speed: 0.005}")
    w("  - {type: motion, name: motion}")
    q = a.quick_spacing
    w("variants:")
    w(f"  # dx = {q * 1000:g} mm; the cone wall kept three spacings thick.")
    w(f"  quick: {{\"sph.spacing\": {q:g}, \"regions.1.cone.base_radius\": {BASE_R + 3 * q:g}, \"regions.1.cone.top_radius\": {TOP_R + 3 * q:g},")
    w("          \"domain.min\": [-0.2, -0.2, -0.05], \"domain.max\": [0.2, 0.2, 0.2], \"output.vtk_interval\": 0.5,")
    w("          \"probes.0.gap\": 0.02, \"probes.0.band\": 0.01}")
    return "\n".join(L) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument("--out", default=os.path.join(here, "..", "configs", "flow_table"))
    p.add_argument("--spacing", type=float, default=0.005)
    p.add_argument("--quick-spacing", type=float, default=0.01)
    p.add_argument("--beta", type=float, default=100)
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rows = ["series,law,yield_stress_pa,spread_mm,table_3_1_mm"]
    for series in MORTARS:
        for law in ("vgm", "bingham"):
            with open(os.path.join(a.out, f"sph_series{series}_{law}.yaml"), "w") as f:
                f.write(scene(series, law, a))
            d = roussel_coussot_spread_mm(series, law)
            rows.append(f"{series},{law},{yield_stress(series, law):.1f},{d:.1f},{MORTARS[series]['spread']}")
            print(f"No.{series} {law}: tau_y {yield_stress(series, law):.0f} Pa, Roussel & Coussot spread {d:.1f} mm "
                  f"(Table 3.1: {MORTARS[series]['spread']} mm)")
    with open(os.path.join(a.out, "roussel_coussot.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main()
