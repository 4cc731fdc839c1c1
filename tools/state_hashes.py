#!/usr/bin/python3
"""The final state hash of every verification, stability and validation scene, run in
deterministic mode for a fixed number of steps: a refactoring that must change no result is checked
by comparing two builds' hashes.

Usage (from the repository root, after building):
    /usr/bin/python3 tools/state_hashes.py [--cfsim build/bin/cfsim] [--steps 400] [--threads 1]
                                          [--methods sph,dem] [--write hashes.json] [--compare hashes.json]
The scenes: every configs/{verification,stability,lflow,flow_table,funnel} file of the given methods
(its `quick` variant where it has one) and, for sph, every case of tools/stability_report.py (the
stiff sweeps, with their --set values). A DEM scene's settle stage runs whole; the step limit counts
the flow after it. --compare exits 1 if any hash differs from the file's.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import stability_report  # noqa: E402  (its CASES are the stiff suite)


def scenes(methods):
    cases = []
    for folder in ("verification", "stability", "lflow", "flow_table", "funnel"):
        for path in sorted(glob.glob(f"configs/{folder}/*.yaml")):
            text = open(path).read()
            method = yaml.safe_load(text).get("method")
            if method not in methods:
                continue
            variant = ["--variant", "quick"] if "\n  quick:" in text else []
            cases.append((os.path.splitext(path)[0].removeprefix("configs/"), path, variant))
    for c in stability_report.CASES if "sph" in methods else []:
        sets = []
        for s in c["sets"]:
            sets += ["--set", s]
        cases.append((f"stability: {c['case']}: {c['params']}", c["scene"], sets))
    return cases


def run(cfsim, scene, extra, steps, threads):
    with tempfile.TemporaryDirectory() as out:
        cmd = [cfsim, "run", scene, "-o", out, "-q", "--threads", str(threads), "--set", "run.deterministic=true",
               "--set", f"time.max_steps={steps}", "--set", "output.vtk=false"] + extra
        res = subprocess.run(cmd, capture_output=True, text=True)
        path = os.path.join(out, "summary.json")
        if not os.path.exists(path):
            return f"exit {res.returncode}: {res.stderr.strip()[-200:]}"
        s = json.load(open(path))
        return s["state_hash"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cfsim", default="build/bin/cfsim")
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--methods", default="sph,dem", help="comma-separated: sph, dem")
    ap.add_argument("--write")
    ap.add_argument("--compare")
    a = ap.parse_args()
    hashes = {}
    for name, scene, extra in scenes(a.methods.split(",")):
        hashes[name] = run(a.cfsim, scene, extra, a.steps, a.threads)
        print(f"{hashes[name]:<18} {name}", flush=True)
    if a.write:
        with open(a.write, "w") as f:
            json.dump({"steps": a.steps, "threads": a.threads, "hashes": hashes}, f, indent=1)
    if a.compare:
        ref = json.load(open(a.compare))["hashes"]
        # The scenes of this run (--methods may run a part of the file's).
        differ = [k for k in hashes if ref.get(k) != hashes[k]]
        for k in differ:
            print(f"DIFFERS: {k}: {ref.get(k)} -> {hashes[k]}")
        print(f"{len(hashes) - len(differ)} of {len(hashes)} identical")
        return 1 if differ else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
