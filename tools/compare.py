#!/usr/bin/python3
"""Runs one family of workability-test scenes and compares it with the dissertation's experiments.

    /usr/bin/python3 tools/compare.py configs/funnel [--variant quick] [--out out/compare/funnel]
    /usr/bin/python3 tools/compare.py configs/lflow/convergence.yaml ...   # a family file of its own name
                                      [--jobs 2] [--reuse] [--doc docs/validation.md]

A family folder holds a `compare.yaml` (its schema is at the end of this docstring), or the family
file is named directly (its scenes are relative to its folder). Every case is
run with `cfsim run` (each seed a run) into OUT/<case>/seed<N>; a run that was cut short and left a
checkpoint is resumed, one that completed is reused with --reuse, so a long family can span several
sittings. The tool then writes OUT/report.md (tables: each metric per case as the seeds' mean and
range, against the experiment where the dissertation gives a number with the error in %, each stated
trend or ordering with its margin against the seed spread, the run time of each case) and PNG plots
beside it. With --doc it replaces the family's section of that file (between
`<!-- compare:FAMILY -->` and `<!-- /compare:FAMILY -->`, appended if absent).
Exit code: 0 when every run completed, 1 otherwise (the report is still written).

compare.yaml:
  family: funnel                      # section name in the doc
  title: Funnel flow, standing-time DEM
  variant: quick                      # default variant ("" for the full scenes); --variant overrides
  metrics:                            # summary.json metrics to tabulate, in order
    - {key: mean_outflow_rate_kg_s, label: mean outflow rate, unit: kg/s, scale: 1}
    - {key: discharge_rate, from: mean_outflow_rate_kg_s, zero_when: no_flow, label: ...}  # derived:
                                      # the source metric, 0 in a run whose zero_when metric is true
  plots:                              # time series, one figure each: a CSV column of every case
    - {csv: balance.csv, x: t, y: mass, label: outflow mass (kg), group_by: group}
  prepare:                            # optional: a scene run once per seed before the cases (e.g. a
    scene: fill.yaml                  # container filled by settling); `pass` hands its output files
    pass: {regions.0.points: points.txt}   # to every case of that seed as --set KEY=<its run>/FILE
  cases:                              # scene relative to the family folder; set: extra --set values
    - {name: s1_06, scene: series1.yaml, set: {dem.standing_time.time: 6 min}, seeds: [1, 2, 3],
       group: series 1, x: 6}
  refine: {key: sph.spacing, values: [0.01, 0.005], labels: [10mm, 5mm]}   # optional: every case
                                      # runs at each value (coarse to fine) as <name>@<label>
  series_metrics:                     # optional: metrics read from a run's CSV, beside summary.json's
    - {csv: front.csv, x: t, y: front, scale: 1000, at: [1, 2], at_key: "front_{}s_mm",
       reach: [100, 200], reach_key: "time_to_{}mm_s"}   # y at x = 1, 2; the first x where y reaches 100, 200
  convergence:                        # optional, with refine: the two finest values against each other
    tolerance_pct: 5
    metrics: [front_1s_mm, time_to_100mm_s, front_distance_mm]
    end_wall: {metric: front_distance_mm, value: 700, margin: 10, drop: [front_distance_mm, front_stop_time_s]}
                                      # a run within margin of the wall: those metrics are not judged
  experiments:                        # numbers from the dissertation
    - {case: s1_06, metric: spread_mm, value: 210, source: Table 3.1, tolerance_pct: 5}
    - {case: s2_16, metric: no_flow, value: true, source: ch. 3.4}
    - {case: s1_06, metric: spread_mm, value_from: {csv: ref.csv, where: {series: 1}, column: spread_mm}}
                                      # a number kept in a CSV beside the family file
  trends:                             # orderings: the seed means must follow the order, over
    - {name: outflow rate falls with standing time (series 1), metric: mean_outflow_rate_kg_s,
       order: decreasing, cases: [s1_06, s1_26, s1_46], source: ch. 3.4}   # cases of one metric,
    - {name: tau_f* falls with flow time, case: s5, metrics: [tau_first, tau_last], order: decreasing}  # or metrics of one case
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_spec(path):
    if os.path.isdir(path):
        path = os.path.join(path, "compare.yaml")
    if not os.path.exists(path):
        sys.exit(f"compare: {path} not found (a family folder needs a compare.yaml; see tools/compare.py)")
    with open(path) as f:
        spec = yaml.safe_load(f)
    for key in ("family", "cases", "metrics"):
        if key not in spec:
            sys.exit(f"compare: {path}: missing key '{key}'")
    names = [c["name"] for c in spec["cases"]]
    if len(set(names)) != len(names):
        sys.exit(f"compare: {path}: case names repeat")
    for e in spec.get("experiments", []):
        if "value_from" in e:
            e["value"] = value_from(e["value_from"], os.path.dirname(path), path)
    if spec.get("refine"):
        spec["cases"] = refined_cases(spec, path)
        names = [c["name"] for c in spec["cases"]]
    for ref in spec.get("experiments", []) + [{"case": c} for t in spec.get("trends", []) for c, _ in trend_items(t)]:
        if ref["case"] not in names:
            sys.exit(f"compare: {path}: unknown case '{ref['case']}' (cases: {', '.join(names)})")
    return spec


def run_one(cfsim, folder, case, seed, variant, out, reuse, threads, extra_sets=None):
    """Runs (or resumes, or reuses) one seed of one case; returns its summary or None."""
    summary_path = os.path.join(out, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
        if reuse and summary.get("status") == "completed":
            return summary
    if os.path.exists(os.path.join(out, "checkpoint.bin")) and reuse:
        cmd = [cfsim, "run", "-q", "--resume", out, "--threads", str(threads)]
    else:
        shutil.rmtree(out, ignore_errors=True)
        cmd = [cfsim, "run", "-q", os.path.join(folder, case["scene"]), "-o", out, "--threads", str(threads),
               "--set", f"run.seed={seed}"]
        if variant:
            cmd += ["--variant", variant]
        for k, v in list((case.get("set") or {}).items()) + list((extra_sets or {}).items()):
            cmd += ["--set", f"{k}={v}"]
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "compare.log"), "w") as log:
        log.write(" ".join(cmd) + "\n")
        log.flush()
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT)
    if not os.path.exists(summary_path):
        print(f"compare: {case['name']} seed {seed}: cfsim exited {rc} without a summary (see {out}/compare.log)",
              file=sys.stderr)
        return None
    with open(summary_path) as f:
        summary = json.load(f)
    if rc != 0:
        print(f"compare: {case['name']} seed {seed}: cfsim exited {rc}, status {summary.get('status')}", file=sys.stderr)
    return summary


def value_from(ref, folder, path):
    """A reference number kept in a CSV beside the family file: the row whose columns match `where`."""
    import csv
    with open(os.path.join(folder, ref["csv"])) as f:
        for row in csv.DictReader(f):
            if all(str(row.get(k)) == str(v) for k, v in ref["where"].items()):
                return float(row[ref["column"]])
    sys.exit(f"compare: {path}: no row of {ref['csv']} matches {ref['where']}")


def refined_cases(spec, path):
    """Every case at every value of the refinement key, coarse to fine: <name>@<label>, with the
    case's own name as `base` and the value's position as `level`. Experiments and trends name the
    finest level's runs."""
    r = spec["refine"]
    values = r["values"]
    labels = r.get("labels") or [str(v) for v in values]
    if len(labels) != len(values):
        sys.exit(f"compare: {path}: refine: {len(values)} values but {len(labels)} labels")
    out = []
    for c in spec["cases"]:
        for level, (v, label) in enumerate(zip(values, labels)):
            rc = dict(c, name=f"{c['name']}@{label}", base=c["name"], level=level, level_label=label,
                      set=dict(c.get("set") or {}, **{r["key"]: v}))
            rc["label"] = f"{c.get('label', c['name'])}, {label}"
            out.append(rc)
    finest = labels[-1]
    for e in spec.get("experiments", []):
        e["case"] = f"{e['case']}@{finest}"
    for t in spec.get("trends", []):
        if "cases" in t:
            t["cases"] = [f"{c}@{finest}" for c in t["cases"]]
        else:
            t["case"] = f"{t['case']}@{finest}"
    return out


def series_metrics(spec, run_dir):
    """The compare.yaml `series_metrics` of one run: y at given x, and the first x where y reaches a
    value (linear interpolation between samples; None past the run's end or if never reached). A
    front that stopped stays where it is, so y past a stopped run's end is its last value."""
    import numpy as np
    out = {}
    summary_path = os.path.join(run_dir, "summary.json")
    stopped = False
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
        # Ended by a probe's stop criterion (ended_by names the probe, whatever it is called).
        stopped = summary.get("status") == "completed" and summary.get("ended_by", "time.end") != "time.end"
    for sm in spec.get("series_metrics", []):
        path = os.path.join(run_dir, sm["csv"])
        keys = [sm["at_key"].format(fmt_num(x)) for x in sm.get("at", [])] + \
               [sm["reach_key"].format(fmt_num(v)) for v in sm.get("reach", [])]
        if not os.path.exists(path):
            out.update({k: None for k in keys})
            continue
        data = np.genfromtxt(path, delimiter=",", names=True)
        if data.size < 2:
            out.update({k: None for k in keys})
            continue
        x, y = data[sm["x"]], data[sm["y"]] * sm.get("scale", 1.0)
        for at in sm.get("at", []):
            key = sm["at_key"].format(fmt_num(at))
            out[key] = float(np.interp(at, x, y)) if at <= x[-1] else (float(y[-1]) if stopped else None)
        for v in sm.get("reach", []):
            key = sm["reach_key"].format(fmt_num(v))
            hit = np.nonzero(y >= v)[0]
            if len(hit) == 0:
                out[key] = None
            elif hit[0] == 0:
                out[key] = float(x[0])
            else:
                k = hit[0]
                out[key] = float(x[k - 1] + (v - y[k - 1]) / (y[k] - y[k - 1]) * (x[k] - x[k - 1]))
    return out


def fmt_num(v):
    return f"{v:g}"


def convergence(spec, cases, table):
    """Per base case and metric: the value at each level, and |finest / next - 1| against the
    tolerance. Metrics of a run that ended at the end wall are not judged (a front at the wall has
    no converged final distance)."""
    conv = spec.get("convergence") or {}
    tol = conv.get("tolerance_pct", 5.0)
    wall = conv.get("end_wall")
    rows = []
    bases = []
    for c in cases:
        if c.get("base") and c["base"] not in bases:
            bases.append(c["base"])
    labels = spec["refine"].get("labels") or [str(v) for v in spec["refine"]["values"]]
    for b in bases:
        # Every level of the refinement, run or not (--cases may have left some out): "—" if not.
        cells = [table.get(f"{b}@{label}", {}) for label in labels]
        at_wall = False
        if wall:
            for cell in cells[-2:]:
                s = cell.get(wall["metric"])
                at_wall |= s is not None and s["kind"] == "num" and s["mean"] >= wall["value"] - wall.get("margin", 0)
        for m in conv.get("metrics", []):
            vals = []
            for cell in cells:
                s = cell.get(m)
                vals.append(None if s is None or s["kind"] != "num" else s["mean"])
            # The two finest levels that have a value; the bar is met only by the two finest of all.
            have = [k for k, v in enumerate(vals) if v is not None]
            compared = have[-2:] if len(have) >= 2 else []
            if at_wall and m in wall.get("drop", []):
                verdict, diff = "end wall", None
            elif not compared:
                verdict, diff = "—", None
            else:
                fine, next_ = vals[compared[1]], vals[compared[0]]
                diff = 100.0 * abs(fine / next_ - 1.0) if next_ != 0 else (0.0 if fine == 0 else math.inf)
                verdict = "yes" if diff <= tol else "**no**"
                if compared != [len(vals) - 2, len(vals) - 1]:
                    verdict = "(" + verdict.strip("*") + ", not the finest)"
            rows.append({"case": b, "metric": m, "values": vals, "labels": labels, "difference_pct": diff, "within": verdict,
                         "compared": [labels[k] for k in compared]})
    return {"tolerance_pct": tol, "rows": rows}


def convergence_lines(spec, conv):
    if not conv["rows"]:
        return []
    labels = conv["rows"][0]["labels"]
    label_of = {m["key"]: m["label"] + (f" ({m['unit']})" if m.get("unit") else "") for m in spec["metrics"]}
    lines = [f"Convergence: each measure at each {spec['refine']['key']}, and the two finest against each other "
             f"(|finest / next − 1|, bar {conv['tolerance_pct']:g} %; \"end wall\": the front reached the channel's end, "
             "so its final distance and stop time are not judged):", "",
             "| case | measure | " + " | ".join(labels) + " | compared | differ | within |",
             "|---|---|" + "---|" * len(labels) + "---|---|---|"]
    for r in conv["rows"]:
        vals = " | ".join("—" if v is None else f"{v:.4g}" for v in r["values"])
        diff = "—" if r["difference_pct"] is None else f"{r['difference_pct']:.1f} %"
        lines.append(f"| {r['case']} | {label_of.get(r['metric'], r['metric'])} | {vals} | {' / '.join(r['compared']) or '—'} | "
                     f"{diff} | {r['within']} |")
    judged = [r for r in conv["rows"] if r["within"] in ("yes", "**no**")]
    ok = sum(r["within"] == "yes" for r in judged)
    coarser = [r for r in conv["rows"] if r["within"].startswith("(")]
    lines += ["", f"At the two finest spacings: {ok} of {len(judged)} judged measures within {conv['tolerance_pct']:g} %; "
              f"{len(coarser)} measures compared only at coarser levels (in parentheses), "
              f"{sum(r['within'] == 'end wall' for r in conv['rows'])} not judged at the end wall.", ""]
    return lines


DERIVED = {}  # key -> (source key, boolean key that makes it 0): compare.yaml metrics with `from`


def metric(summary, key):
    if summary is None:
        return None
    if key in DERIVED:
        source, zero_when = DERIVED[key]
        return 0.0 if metric(summary, zero_when) is True else metric(summary, source)
    if key == "particles":
        return (summary.get("particles") or {}).get("total")
    if key in ("wall_s", "steps", "simulated_time_s", "particle_steps_per_second"):
        return summary.get(key)
    if key in summary.get("_series", {}):
        return summary["_series"][key]
    return summary.get("metrics", {}).get(key)


def stats(values):
    """Mean, min, max of the numbers; for booleans, how many are true."""
    vals = [v for v in values if v is not None]
    if not vals:
        return None
    if all(isinstance(v, bool) for v in vals):
        return {"kind": "bool", "true": sum(vals), "n": len(vals)}
    vals = [float(v) for v in vals]
    return {"kind": "num", "mean": statistics.fmean(vals), "min": min(vals), "max": max(vals), "n": len(vals),
            "sd": statistics.stdev(vals) if len(vals) > 1 else 0.0}


def fmt_stat(s, scale=1.0):
    if s is None:
        return "—"
    if s["kind"] == "bool":
        return f"{s['true']}/{s['n']} yes"
    if s["n"] == 1 or s["max"] == s["min"]:
        return f"{s['mean'] * scale:.4g}"
    return f"{s['mean'] * scale:.4g} ({s['min'] * scale:.4g}–{s['max'] * scale:.4g})"


def trend_items(trend):
    """The (case, metric) cells an ordering runs over: several cases of one metric, or several
    metrics (e.g. first and last sample) of one case."""
    if "metrics" in trend:
        return [(trend["case"], m) for m in trend["metrics"]]
    return [(c, trend["metric"]) for c in trend["cases"]]


def check_trend(trend, table):
    """Whether the seed means follow the stated order; margin = the smallest gap between the seed
    ranges of neighbours in the order (positive: the ranges do not overlap, beyond the seed spread)."""
    sign = 1.0 if trend.get("order", "increasing") == "increasing" else -1.0
    cells = [table[c].get(m) for c, m in trend_items(trend)]
    if any(c is None or c["kind"] != "num" for c in cells):
        return {"reproduced": None, "margin": None, "beyond_spread": None}
    ok, margin = True, math.inf
    for a, b in zip(cells, cells[1:]):
        ok &= sign * (b["mean"] - a["mean"]) > 0
        margin = min(margin, (b["min"] - a["max"]) if sign > 0 else (a["min"] - b["max"]))
    return {"reproduced": ok, "margin": margin, "beyond_spread": ok and margin > 0}


def plots(spec, cases, outputs, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    files = []
    figures = []  # (plot spec, its cases, file suffix): one per plot, or per value of its figure_by key
    for k, p in enumerate(spec.get("plots", [])):
        if p.get("figure_by"):
            values = list(dict.fromkeys(c.get(p["figure_by"], "") for c in cases))
            for j, v in enumerate(values):
                figures.append((dict(p, title_suffix=v), [c for c in cases if c.get(p["figure_by"], "") == v], f"{k}_{j}"))
        else:
            figures.append((p, cases, f"{k}"))
    for p, fig_cases, suffix in figures:
        fig, ax = plt.subplots(figsize=(7.5, 4.6))
        groups = sorted({c.get(p.get("group_by", "group"), "") for c in fig_cases})
        colours = {g: plt.cm.tab10(i % 10) for i, g in enumerate(groups)}
        styles = [":", "-.", "--", "-"] if spec.get("refine") else ["-", "--", ":", "-."]
        for ci, case in enumerate(fig_cases):
            g = case.get(p.get("group_by", "group"), "")
            same = [c for c in fig_cases if c.get(p.get("group_by", "group"), "") == g]
            style = styles[same.index(case) % len(styles)]
            for si, run_dir in enumerate(outputs[case["name"]]):
                path = os.path.join(run_dir, p["csv"])
                if not os.path.exists(path):
                    continue
                data = np.genfromtxt(path, delimiter=",", names=True)
                if data.size < 2 or p["x"] not in data.dtype.names or p["y"] not in data.dtype.names:
                    continue
                ax.plot(data[p["x"]], data[p["y"]] * p.get("scale", 1.0), style, color=colours[g], lw=1.2,
                        alpha=0.85 if si == 0 else 0.45, label=case.get("label", case["name"]) if si == 0 else None)
        ax.set_xlabel(p.get("xlabel", p["x"]))
        ax.set_ylabel(p.get("label", p["y"]))
        ax.set_title(f"{spec.get('title', spec['family'])}" + (f": {p['title_suffix']}" if p.get("title_suffix") else "")
                     + (f" ({spec['variant_used']})" if spec.get("variant_used") else ""))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        name = f"{spec['family']}_{suffix}.png"
        fig.savefig(os.path.join(out_dir, name), dpi=110)
        plt.close(fig)
        files.append(name)
    # Each experimental number beside the model's seed mean and range.
    exps = [e for e in spec.get("experiments", []) if not isinstance(e["value"], bool)]
    if exps:
        fig, ax = plt.subplots(figsize=(7.5, 3.8))
        xs = np.arange(len(exps))
        for i, e in enumerate(exps):
            s = spec["table"][e["case"]].get(e["metric"])
            ax.plot(i, e["value"], "ks", label="experiment" if i == 0 else None)
            if s and s["kind"] == "num":
                m = next((m for m in spec["metrics"] if m["key"] == e["metric"]), {"scale": 1})
                sc = m.get("scale", 1.0)
                ax.errorbar(i, s["mean"] * sc, yerr=[[s["mean"] * sc - s["min"] * sc], [s["max"] * sc - s["mean"] * sc]],
                            fmt="o", color="tab:red", capsize=4, label="cfsim (seed range)" if i == 0 else None)
        ax.set_xticks(xs)
        ax.set_xticklabels([f"{e['case']}\n{e['metric']}" for e in exps], fontsize=7)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(f"{spec.get('title', spec['family'])}: against the experiments")
        fig.tight_layout()
        name = f"{spec['family']}_experiments.png"
        fig.savefig(os.path.join(out_dir, name), dpi=110)
        plt.close(fig)
        files.append(name)
    return files


def report(spec, cases, table, walls, failures, pngs, command, doc_dir, out_dir):
    rel = os.path.relpath(out_dir, doc_dir) if doc_dir else "."
    lines = [f"### {spec.get('title', spec['family'])}", "",
             f"Made by `{command}`" + (f" (variant `{spec['variant_used']}`)" if spec.get("variant_used") else " (full scenes)")
             + f", {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.", ""]
    if spec.get("notes"):
        lines += [spec["notes"].strip(), ""]
    metrics = spec["metrics"]
    lines += ["| case | seeds | " + " | ".join(m["label"] + (f" ({m['unit']})" if m.get("unit") else "") for m in metrics) + " | wall s per run (median) |",
              "|---|---|" + "---|" * len(metrics) + "---|"]
    for c in cases:
        t = table[c["name"]]
        w = walls[c["name"]]
        wall = f"{statistics.median(w):.1f}" if w else "—"
        lines.append(f"| {c.get('label', c['name'])} | {len(c.get('seeds', [1]))} | "
                     + " | ".join(fmt_stat(t.get(m["key"]), m.get("scale", 1.0)) for m in metrics) + f" | {wall} |")
    lines.append("")
    if spec.get("experiments"):
        lines += ["Against the experiments:", "", "| case | metric | experiment | cfsim (seed mean, range) | error | source |",
                  "|---|---|---|---|---|---|"]
        for e in spec["experiments"]:
            m = next((m for m in metrics if m["key"] == e["metric"]), {"scale": 1.0, "label": e["metric"]})
            s = table[e["case"]].get(e["metric"])
            if isinstance(e["value"], bool):
                got = fmt_stat(s)
                if s is None:
                    err = "—"
                else:
                    agree = s["true"] == s["n"] if e["value"] else s["true"] == 0
                    err = "agrees" if agree else "differs"
                lines.append(f"| {e['case']} | {m['label']} | {'yes' if e['value'] else 'no'} | {got} | {err} | {e.get('source', '')} |")
            else:
                if s is None or s["kind"] != "num":
                    lines.append(f"| {e['case']} | {m['label']} | {e['value']} | — | — | {e.get('source', '')} |")
                    continue
                pct = 100.0 * (s["mean"] * m.get("scale", 1.0) / e["value"] - 1.0)
                tol = e.get("tolerance_pct")
                verdict = f" ({'within' if abs(pct) <= tol else 'outside'} {tol} %)" if tol is not None else ""
                lines.append(f"| {e['case']} | {m['label']} | {e['value']} | {fmt_stat(s, m.get('scale', 1.0))} | "
                             f"{pct:+.1f} %{verdict} | {e.get('source', '')} |")
        lines.append("")
    if spec.get("convergence_table"):
        lines += convergence_lines(spec, spec["convergence_table"])
    if spec.get("trends"):
        lines += ["Trends and orderings (margin: the smallest gap between neighbouring seed ranges; positive means "
                  "beyond the seed spread):", "", "| claim | metric | order over | reproduced | margin | beyond seed spread |",
                  "|---|---|---|---|---|---|"]
        for t in spec["trends"]:
            r = check_trend(t, table)
            items = trend_items(t)
            m = next((m for m in metrics if m["key"] == items[0][1]), {"scale": 1.0, "unit": ""})
            margin = "—" if r["margin"] is None else f"{r['margin'] * m.get('scale', 1.0):.3g} {m.get('unit', '')}"
            yes = {True: "yes", False: "**no**", None: "—"}
            over = ", ".join(t["metrics"]) + f" of {t['case']}" if "metrics" in t else ", ".join(t["cases"])
            lines.append(f"| {t['name']} | {t.get('metric', 'see order')} | {over} ({t.get('order', 'increasing')}) | "
                         f"{yes[r['reproduced']]} | {margin} | {yes[r['beyond_spread']]} |")
        lines.append("")
    if failures:
        lines += ["Runs that did not complete: " + ", ".join(failures), ""]
    for p in pngs:
        lines += [f"![{p}]({rel}/{p})", ""]
    return "\n".join(lines)


def replace_section(doc, family, body):
    begin, end = f"<!-- compare:{family} -->", f"<!-- /compare:{family} -->"
    text = open(doc).read() if os.path.exists(doc) else ""
    block = f"{begin}\n{body}\n{end}"
    if begin in text and end in text:
        a, b = text.index(begin), text.index(end) + len(end)
        text = text[:a] + block + text[b:]
    else:
        text = text.rstrip("\n") + "\n\n" + block + "\n"
    with open(doc, "w") as f:
        f.write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("family", help="a folder with a compare.yaml, e.g. configs/funnel")
    ap.add_argument("--variant", default=None, help="scene variant for every case (default: compare.yaml's; 'full': none)")
    ap.add_argument("--out", default=None, help="output folder (default out/compare/<family>[_variant])")
    ap.add_argument("--jobs", type=int, default=1, help="runs at the same time")
    ap.add_argument("--threads", type=int, default=1, help="threads per run")
    ap.add_argument("--reuse", action="store_true", help="keep completed runs, resume cut-short ones")
    ap.add_argument("--cases", default=None, help="comma-separated case names (default: all)")
    ap.add_argument("--seeds", type=int, default=None, help="use only the first N seeds of each case")
    ap.add_argument("--doc", default=None, help="markdown file whose family section is replaced")
    ap.add_argument("--cfsim", default=os.path.join(ROOT, "build", "bin", "cfsim"))
    a = ap.parse_args()

    family_path = os.path.abspath(a.family)
    folder = family_path if os.path.isdir(family_path) else os.path.dirname(family_path)
    spec = load_spec(family_path)
    for m in spec["metrics"]:
        if "from" in m:
            DERIVED[m["key"]] = (m["from"], m["zero_when"])
    variant = spec.get("variant", "") if a.variant is None else ("" if a.variant == "full" else a.variant)
    spec["variant_used"] = variant
    cases = spec["cases"]
    if a.cases:
        want = a.cases.split(",")
        cases = [c for c in cases if c["name"] in want]
    for c in cases:
        c.setdefault("seeds", [1])
        if a.seeds:
            c["seeds"] = c["seeds"][: a.seeds]
    out_dir = os.path.abspath(a.out or os.path.join(ROOT, "out", "compare", spec["family"] + (f"_{variant}" if variant else "")))
    os.makedirs(out_dir, exist_ok=True)

    jobs = [(c, s) for c in cases for s in c["seeds"]]
    results = {}
    t0 = time.time()

    # The per-seed preparation runs first (all seeds at once), its files then feed that seed's cases.
    prepared = {}
    if spec.get("prepare"):
        prep = dict(spec["prepare"], name="prepare")
        seeds = sorted({s for c in cases for s in c["seeds"]})

        def prepare(seed):
            d = os.path.join(out_dir, "prepare", f"seed{seed}")
            r = run_one(a.cfsim, folder, prep, seed, variant, d, a.reuse, a.threads)
            return seed, d, r

        with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
            for seed, d, r in pool.map(prepare, seeds):
                if r is None or r.get("status") != "completed":
                    sys.exit(f"compare: the preparation run of seed {seed} failed (see {d}/compare.log)")
                prepared[seed] = {k: os.path.join(d, f) for k, f in (prep.get("pass") or {}).items()}
                print(f"compare: prepare seed {seed}: ok ({r.get('wall_s', 0):.1f} s)", flush=True)

    def work(job):
        c, s = job
        d = os.path.join(out_dir, c["name"], f"seed{s}")
        r = run_one(a.cfsim, folder, c, s, variant, d, a.reuse, a.threads, prepared.get(s))
        print(f"compare: {c['name']} seed {s}: {'ok' if r and r.get('status') in ('completed', 'stopped') else 'FAILED'}"
              f" ({r.get('wall_s', 0) if r else 0:.1f} s)", flush=True)
        return job, d, r

    with ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for (c, s), d, r in pool.map(work, jobs):
            results[(c["name"], s)] = (d, r)

    table, walls, outputs, failures = {}, {}, {}, []
    all_keys = {m["key"] for m in spec["metrics"]} | {e["metric"] for e in spec.get("experiments", [])} \
        | {m for t in spec.get("trends", []) for _, m in trend_items(t)} | set((spec.get("convergence") or {}).get("metrics", []))
    for c in cases:
        summaries = [results[(c["name"], s)][1] for s in c["seeds"]]
        outputs[c["name"]] = [results[(c["name"], s)][0] for s in c["seeds"]]
        for s, r, d in zip(c["seeds"], summaries, outputs[c["name"]]):
            if r is None or r.get("status") != "completed":
                failures.append(f"{c['name']} seed {s}")
            if r is not None and spec.get("series_metrics"):
                r["_series"] = series_metrics(spec, d)
        table[c["name"]] = {k: stats([metric(r, k) for r in summaries]) for k in all_keys}
        walls[c["name"]] = [r["wall_s"] for r in summaries if r and "wall_s" in r]
    # Trends and experiments may name cases left out with --cases: keep only what ran.
    spec["experiments"] = [e for e in spec.get("experiments", []) if e["case"] in table]
    spec["trends"] = [t for t in spec.get("trends", []) if all(c in table for c, _ in trend_items(t))]
    spec["table"] = table
    pngs = plots(spec, cases, outputs, out_dir)
    spec["convergence_table"] = convergence(spec, cases, table) if spec.get("refine") else None
    command = "/usr/bin/python3 tools/compare.py " + os.path.relpath(family_path, ROOT) + \
        (f" --variant {a.variant}" if a.variant else "") + (f" --cases {a.cases}" if a.cases else "") + \
        (f" --seeds {a.seeds}" if a.seeds else "")
    doc_dir = os.path.dirname(os.path.abspath(a.doc)) if a.doc else out_dir
    if a.doc:
        # The doc's figures live beside it, under docs/validation/.
        fig_dir = os.path.join(doc_dir, "validation")
        os.makedirs(fig_dir, exist_ok=True)
        for p in pngs:
            shutil.copy(os.path.join(out_dir, p), os.path.join(fig_dir, p))
        body = report(spec, cases, table, walls, failures, pngs, command, doc_dir, fig_dir)
        replace_section(a.doc, spec["family"], body)
    body = report(spec, cases, table, walls, failures, pngs, command, out_dir, out_dir)
    with open(os.path.join(out_dir, "report.md"), "w") as f:
        f.write(body + "\n")
    with open(os.path.join(out_dir, "table.json"), "w") as f:
        json.dump({"family": spec["family"], "variant": variant, "table": table, "wall_s": walls,
                   "trends": {t["name"]: check_trend(t, table) for t in spec.get("trends", [])},
                   "convergence": spec["convergence_table"]}, f, indent=2)
    print(body)
    print(f"compare: {len(jobs)} runs in {time.time() - t0:.0f} s; report in {out_dir}/report.md")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
