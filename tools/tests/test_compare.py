"""Unit tests of tools/compare.py's refinement study: the cases it expands, the measures it reads
from a run's CSV, and the verdict on the two finest levels. Run by ctest (label unit):
    /usr/bin/python3 -m unittest discover -s tools/tests
"""
import json
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import compare  # noqa: E402


def write_run(folder, ts, fronts, ended_by="time.end"):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "front.csv"), "w") as f:
        f.write("t,front\n" + "".join(f"{t},{x}\n" for t, x in zip(ts, fronts)))
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump({"status": "completed", "ended_by": ended_by, "metrics": {}}, f)


SERIES = {"series_metrics": [{"csv": "front.csv", "x": "t", "y": "front", "scale": 1000, "at": [1, 2, 5],
                              "at_key": "front_{}s_mm", "reach": [100, 250], "reach_key": "time_to_{}mm_s"}]}


class SeriesMetrics(unittest.TestCase):
    def test_front_at_times_and_time_to_reach_are_interpolated(self):
        # x = 0.1 t m: 100 mm at 1 s, 200 mm at 2 s; the run ends at 3 s, so 5 s is unknown and
        # 250 mm is reached at 2.5 s.
        with tempfile.TemporaryDirectory() as d:
            ts = [0.05 * k for k in range(61)]
            write_run(d, ts, [0.1 * t for t in ts])
            m = compare.series_metrics(SERIES, d)
        self.assertAlmostEqual(m["front_1s_mm"], 100.0, places=9)
        self.assertAlmostEqual(m["front_2s_mm"], 200.0, places=9)
        self.assertIsNone(m["front_5s_mm"])
        self.assertAlmostEqual(m["time_to_100mm_s"], 1.0, places=9)
        self.assertAlmostEqual(m["time_to_250mm_s"], 2.5, places=9)

    def test_a_stopped_front_stays_where_it_stopped(self):
        with tempfile.TemporaryDirectory() as d:
            ts = [0.05 * k for k in range(61)]
            write_run(d, ts, [0.04 * min(t, 2.0) for t in ts], ended_by="front: speed below 0.015 m/s")
            m = compare.series_metrics(SERIES, d)
        self.assertAlmostEqual(m["front_5s_mm"], 80.0, places=9)
        self.assertIsNone(m["time_to_100mm_s"])  # never reached


class Refinement(unittest.TestCase):
    def spec(self):
        return {"refine": {"key": "sph.spacing", "values": [0.01, 0.005, 0.0025], "labels": ["10mm", "5mm", "2.5mm"]},
                "cases": [{"name": "a", "scene": "a.yaml", "set": {"time.end": 3}}],
                "experiments": [{"case": "a", "metric": "d", "value": 1}],
                "trends": [{"name": "t", "metric": "d", "cases": ["a"]}],
                "convergence": {"tolerance_pct": 5, "metrics": ["d", "v"],
                                "end_wall": {"metric": "d", "value": 700, "margin": 10, "drop": ["d"]}}}

    def test_every_case_runs_at_every_level_and_the_finest_stands_for_it(self):
        spec = self.spec()
        cases = compare.refined_cases(spec, "x.yaml")
        self.assertEqual([c["name"] for c in cases], ["a@10mm", "a@5mm", "a@2.5mm"])
        self.assertEqual(cases[1]["set"], {"time.end": 3, "sph.spacing": 0.005})
        self.assertEqual(spec["experiments"][0]["case"], "a@2.5mm")
        self.assertEqual(spec["trends"][0]["cases"], ["a@2.5mm"])

    def table(self, d, v):
        return {f"a@{lab}": {"d": compare.stats([x]), "v": compare.stats([y])}
                for lab, x, y in zip(["10mm", "5mm", "2.5mm"], d, v)}

    def test_the_two_finest_levels_are_judged_against_the_tolerance(self):
        spec = self.spec()
        cases = compare.refined_cases(spec, "x.yaml")
        rows = compare.convergence(spec, cases, self.table([100, 150, 156], [1.0, 2.0, 2.2]))["rows"]
        by = {r["metric"]: r for r in rows}
        self.assertAlmostEqual(by["d"]["difference_pct"], 4.0, places=9)
        self.assertEqual(by["d"]["within"], "yes")
        self.assertAlmostEqual(by["v"]["difference_pct"], 10.0, places=9)
        self.assertEqual(by["v"]["within"], "**no**")

    def test_a_front_at_the_end_wall_is_not_judged_by_its_final_distance(self):
        spec = self.spec()
        cases = compare.refined_cases(spec, "x.yaml")
        rows = compare.convergence(spec, cases, self.table([300, 600, 695], [1.0, 2.0, 2.02]))["rows"]
        by = {r["metric"]: r for r in rows}
        self.assertEqual(by["d"]["within"], "end wall")
        self.assertEqual(by["v"]["within"], "yes")

    def test_a_level_not_run_leaves_the_finest_two_unjudged(self):
        spec = self.spec()
        cases = compare.refined_cases(spec, "x.yaml")
        table = self.table([100, 150, 156], [1.0, 2.0, 2.2])
        del table["a@2.5mm"]
        by = {r["metric"]: r for r in compare.convergence(spec, cases[:2], table)["rows"]}
        self.assertEqual(by["d"]["values"], [100.0, 150.0, None])
        self.assertEqual(by["d"]["compared"], ["10mm", "5mm"])
        self.assertEqual(by["d"]["within"], "(no, not the finest)")


class ValueFrom(unittest.TestCase):
    def test_a_reference_number_is_read_from_the_csv_row_that_matches(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "ref.csv"), "w") as f:
                f.write("series,law,spread_mm\n5,vgm,107.5\n6,vgm,130.7\n")
            self.assertEqual(compare.value_from({"csv": "ref.csv", "where": {"series": 6, "law": "vgm"}, "column": "spread_mm"},
                                                d, "x.yaml"), 130.7)
            with self.assertRaises(SystemExit):
                compare.value_from({"csv": "ref.csv", "where": {"series": 7}, "column": "spread_mm"}, d, "x.yaml")


if __name__ == "__main__":
    unittest.main()
