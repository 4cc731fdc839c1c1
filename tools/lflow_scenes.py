#!/usr/bin/python3
"""Writes the L-flow scenes of configs/lflow/ (dissertation §3.5 and §5.4, Tables 3.1 and 5.1).

The L-box geometry is this project's reconstruction (the dissertation's Fig. 3.8 is missing): every
dimension is an argument here, and each written scene states the values it was made with. A scene
file is plain YAML (the scene format has no expressions), so a change of one dimension is made by
rerunning this script, e.g.

    tools/lflow_scenes.py --channel-length 0.6 --out /tmp/lbox

Without arguments it rewrites configs/lflow/ as committed (the 12 cases of 2D and the 3D option).
"""
import argparse
import math
import os

# Table 5.1 and the Table 3.1 masses per m^3 of the dissertation: density = sum of the masses.
MORTARS = {
    5: dict(wc=0.40, density=2198, tau0=1254, eta_b=833),
    6: dict(wc=0.45, density=2158, tau0=379, eta_b=560),
    7: dict(wc=0.55, density=2084, tau0=111, eta_b=457),
}
MODELS = {
    "vgm_slip": "vgm with Murata's slip resistance (murata_slip, Table 5.1) on every wall",
    "bingham_slip": "regularized Bingham (Papanastasiou) with Murata's slip resistance on every wall",
    "vgm_free_slip": "vgm with free-slip walls (no slip resistance: the source's 'nss' case)",
    "vgm_no_slip": "vgm with no-slip walls",
}


def fmt(v):
    return f"{v:.6g}"


def vec(*v):
    return "[" + ", ".join(fmt(x) for x in v) + "]"


def scene(series, model, a, dim=2):
    m = MORTARS[series]
    dx = a.spacing
    Lc, Hf, Hch, Hc, Lch = a.chamber_length, a.fill_height, a.chamber_height, a.channel_height, a.channel_length
    W = a.width
    # The gate covers the opening under the chamber's front wall; the two meet between two lattice
    # rows (rows sit at (k + 1/2) dx), so no row belongs to both and none is missing.
    split = math.ceil(Hc / dx - 1e-9) * dx
    gate_top_end = split + a.gate_speed * a.gate_time
    x_end = Lc + Lch
    top = max(Hch, gate_top_end)
    three = dim == 3
    z = (lambda *v: list(v) + [0.0]) if three else (lambda *v: list(v))
    zw = (lambda *v: list(v) + [W]) if three else (lambda *v: list(v))
    side_z = ", z-, z+" if three else ""
    if model == "bingham_slip":
        law = (f"{{law: regularized_bingham, density: {m['density']}, yield_stress: {m['tau0']}, "
               f"plastic_viscosity: {m['eta_b']}, beta: \"{fmt(a.beta)} s\"}}")
    else:
        law = f"{{law: vgm, density: {m['density']}, preset: mortar_no{series}}}"
    if model in ("vgm_slip", "bingham_slip"):
        wall = f"{{law: murata_slip, preset: mortar_no{series}}}"
    elif model == "vgm_free_slip":
        wall = "{viscous: free_slip}"
    else:
        wall = "{viscous: no_slip}"
    gate = wall[:-1] + f", adhesion: false, motion: [{{until: {fmt(a.gate_time)}, velocity: {vec(*z(0, a.gate_speed))}}}]}}"
    name = f"lflow_series{series}_{model}" + ("_3d" if three else "")
    lines = []
    w = lines.append
    w(f"# L-flow test (dissertation 3.5, 5.4) of mortar No.{series} (W/C {m['wc']}): {MODELS[model]}.")
    w("# Written by tools/lflow_scenes.py; change a dimension there, not here (it appears in several places).")
    w("# GEOMETRY RECONSTRUCTED (from dissertation 3.5; its Fig. 3.8 is missing): x along the channel from the")
    w("# chamber's back wall, y up, the gate's inner face at x = chamber_length.")
    w(f"#   chamber_length {fmt(Lc)} m, fill_height {fmt(Hf)} m (2.5 L over a {fmt(W)} m width), chamber_height {fmt(Hch)} m,")
    w(f"#   channel_height {fmt(Hc)} m (the gate's opening; the fixed front wall above it), channel_length {fmt(Lch)} m,")
    w(f"#   gate lifted at {fmt(a.gate_speed)} m/s for {fmt(a.gate_time)} s ({fmt(a.gate_speed * a.gate_time)} m), width {fmt(W)} m"
      + (" (3D)." if three else " (2D: the vertical mid-plane, as the source's particle counts imply)."))
    w("#   No channel roof: the mortar stays far below channel_height once it has left the opening.")
    w("#   The gate slides up through the front wall's rows (both are boundary particles; where they overlap")
    w("#   during the lift, above the opening, the wall is counted twice by the fluid next to it).")
    w("#   The gate pushes only (adhesion: false): the WCSPH tension where the mortar parts from the rising")
    w("#   gate is not felt, so the gate no longer drags mortar up with it (docs/lflow_results.md).")
    w(f"# Mortar density {m['density']} kg/m^3: the sum of the Table 3.1 masses per m^3 (dissertation 3.2).")
    if model == "bingham_slip":
        w(f"# Bingham tau0 = {m['tau0']} Pa, eta_b = {m['eta_b']} Pa.s (Table 5.1). The source gives no regularisation;")
        w(f"# beta = {fmt(a.beta)} s: the yield term (1 - exp(-beta gamma_dot)) is within 1 % of Bingham's above")
        w(f"# gamma_dot = {fmt(math.log(100) / a.beta)} 1/s, and the creep of an unyielded region (viscosity eta_b + tau0 beta)")
        w("# is far below the 0.015 m/s stop speed. (1 % above 0.01 1/s would need beta >= 460 s; with the")
        w("# implicit solve that costs more CG iterations: docs/lflow_results.md gives the sensitivity.)")
    if model != "bingham_slip":
        w(f"# VGM (Table 5.1 preset mortar_no{series}), sigma_n = max(p, 0), the source's stress branch rule.")
    w(f"# Resolution: dx = {fmt(dx)} m gives {round(Lc / dx)} x {round(Hf / dx - 0.5 + 1e-9)} = "
      f"{round(Lc / dx) * round(Hf / dx - 0.5 + 1e-9)} mortar particles in 2D (the source: 2376, dissertation 5.4).")
    w(f"# c0 = {fmt(a.sound_speed)} m/s as in the draft series (g L / c0^2 ~ 1 %: see the run's warning).")
    w("# Stop: the front (farthest mortar particle beyond the gate face) moves slower than 0.015 m/s (the")
    w(f"# source's criterion) over {fmt(a.stop_window)} s, looked at only once the gate is up (t >= {fmt(a.gate_time)} s).")
    w(f"name: {name}")
    w(f"description: L-flow, mortar No.{series}, {model.replace('_', ' ')}" + (", 3D" if three else ", 2D"))
    w("method: sph")
    w(f"dimension: {dim}")
    margin = max(0.03, 4 * dx)  # beyond the three wall layers
    lo = [-margin] * dim
    hi = [x_end + margin, top + margin] + ([W + margin] if three else [])
    w(f"domain: {{min: {vec(*lo)}, max: {vec(*hi)}}}")
    w(f"gravity: {vec(*z(0, -9.81))}")
    w("sph:")
    w(f"  spacing: {fmt(dx)}")
    w(f"  sound_speed: {fmt(a.sound_speed)}")
    w("  artificial_viscosity: 0.05")
    w("  viscosity: implicit")
    w("materials:")
    w(f"  mortar: {law}")
    w("boundaries:")
    w(f"  box: {wall}")
    w(f"  gate: {gate}")
    w("regions:")
    w(f"  - {{name: mortar, material: mortar, box: {{min: {vec(*z(0, 0))}, max: {vec(*zw(Lc, Hf))}}}, offset: {vec(*([0.5] * dim))}, pressure: hydrostatic}}")
    off = vec(*([0.5] * dim))
    w(f"  - {{name: back_wall_and_floor, boundary: box, walls: {{min: {vec(*z(0, 0))}, max: {vec(*zw(x_end, Hch))}, sides: [x-, y-{side_z}]}}, offset: {off}}}")
    w(f"  - {{name: end_wall, boundary: box, walls: {{min: {vec(*z(0, 0))}, max: {vec(*zw(x_end, Hc))}, sides: [x+]}}, offset: {off}}}")
    w(f"  - {{name: front_wall, boundary: box, walls: {{min: {vec(*z(0, split))}, max: {vec(*zw(Lc, Hch))}, sides: [x+]}}, offset: {off}}}")
    w(f"  - {{name: gate, boundary: gate, walls: {{min: {vec(*z(0, 0))}, max: {vec(*zw(Lc, split))}, sides: [x+]}}, offset: {off}}}")
    w(f"time: {{end: {fmt(a.end_time)}}}")
    w(f"output: {{vtk_interval: {fmt(a.vtk_interval)}, probe_interval: {fmt(a.probe_interval)}, checkpoint_interval: \"10 min\"}}")
    w("probes:")
    w(f"  - {{type: front, name: front, axis: x, origin: {fmt(Lc)}, stop_speed: 0.015, stop_window: {fmt(a.stop_window)}, "
      f"stop_after: {fmt(a.gate_time)}, print_interval: 0.25}}")
    if model != "bingham_slip":
        w("  # tau_f* and eta_t over the moving particles (dissertation 5.4: Figs. 5.6-5.8), and in the lower and the upper half")
        w("  # of the column in the chamber (tau_f* is larger low in the column).")
        w("  - {type: field_means, name: vgm_means, fields: [tau_f_star, eta_t, normal_stress], min_speed: 0.015}")
        w(f"  - {{type: field_means, name: vgm_low, fields: [tau_f_star, eta_t], min_speed: 0.015, max: {vec(*zw(Lc, Hf / 2))}}}")
        w(f"  - {{type: field_means, name: vgm_high, fields: [tau_f_star, eta_t], min_speed: 0.015, min: {vec(*z(-1, Hf / 2))}, max: {vec(*zw(Lc, 1))}}}")
    w("  - {type: motion, name: motion}")
    if a.variants and not three:
        q = a.quick_spacing
        w("variants:")
        w(f"  # CI size: dx = {fmt(q)} m ({round(Lc / q)} x {round(Hf / q - 0.5 + 1e-9)} mortar particles), the same stop criterion.")
        w(f"  quick: {{\"sph.spacing\": {fmt(q)}, \"time.end\": {fmt(a.quick_end_time)}, \"output.vtk_interval\": 0.5}}")
    return name, "\n".join(lines) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument("--out", default=os.path.join(here, "..", "configs", "lflow"))
    p.add_argument("--chamber-length", type=float, default=0.1)
    p.add_argument("--fill-height", type=float, default=0.25)
    p.add_argument("--chamber-height", type=float, default=0.3)
    p.add_argument("--channel-height", type=float, default=0.15)
    p.add_argument("--channel-length", type=float, default=0.7)
    p.add_argument("--width", type=float, default=0.1, help="channel and chamber width (m): 3D only")
    p.add_argument("--gate-speed", type=float, default=0.1)
    p.add_argument("--gate-time", type=float, default=2.5)
    p.add_argument("--spacing", type=float, default=0.1 / 31, help="dx (m); 0.1/31: 31 x 77 = 2387 mortar particles")
    p.add_argument("--quick-spacing", type=float, default=0.01)
    p.add_argument("--spacing-3d", type=float, default=0.0125)
    p.add_argument("--sound-speed", type=float, default=16)
    p.add_argument("--beta", type=float, default=100)
    p.add_argument("--end-time", type=float, default=30)
    p.add_argument("--quick-end-time", type=float, default=25)
    p.add_argument("--stop-window", type=float, default=0.5)
    p.add_argument("--probe-interval", type=float, default=0.05)
    p.add_argument("--vtk-interval", type=float, default=0.25)
    p.add_argument("--no-variants", dest="variants", action="store_false", help="omit the variants: block")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    for series in MORTARS:
        for model in MODELS:
            name, text = scene(series, model, a)
            with open(os.path.join(a.out, f"series{series}_{model}.yaml"), "w") as f:
                f.write(text)
    a3 = argparse.Namespace(**vars(a))
    a3.spacing, a3.end_time, a3.vtk_interval = a.spacing_3d, 10, 0.5
    name, text = scene(6, "vgm_slip", a3, dim=3)
    with open(os.path.join(a.out, "series6_vgm_slip_3d.yaml"), "w") as f:
        f.write(text)


if __name__ == "__main__":
    main()
