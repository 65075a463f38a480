"""The `millsense` Python package (python/millsense) on real folders: the
end-to-end quick run (MILLSENSE_PY_RUN), the study's sweep summary and a
liner comparison kept in docs/results. Run by ctest with Debian's python3."""

import math
import os
import sys
import tempfile
import unittest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))

import millsense  # noqa: E402


class PackageTest(unittest.TestCase):
    def run_dir(self):
        d = os.environ.get("MILLSENSE_PY_RUN")
        if not d or not os.path.isfile(os.path.join(d, "analysis", "analysis.json")):
            self.skipTest("MILLSENSE_PY_RUN is not an analysed run folder")
        return d

    def test_a_run_in_three_lines(self):
        run = millsense.read_run(self.run_dir())
        f = run.average_forces
        theta, fn_ff = f["theta_deg"], f["FN_FF"]
        self.assertEqual(len(theta), len(fn_ff))
        self.assertAlmostEqual(theta[1] - theta[0], run.analysis["bin_deg"], places=9)
        self.assertTrue(fn_ff.max() > 0)
        # the summary and the analysis as dicts; the signals by the schema's names
        self.assertGreater(run.summary["p_dem_mill_w"], 0)
        self.assertEqual(run.analysis["p_dem_ring_w"], run.summary["p_dem_ring_w"])
        name = run.sensors[0]["name"]
        fx, fy, fz, tz = run.sheet(name, "FF")
        self.assertEqual(len(fx), run.summary["signal_rows"])
        self.assertEqual(len(run.signals), run.summary["signal_rows"])
        # the mean ring torque over the window is the summary's, from the same rows
        t = run.signals["t_s"]
        w = (t >= run.summary["window_start_s"]) & (t <= run.summary["window_end_s"])
        ring = run.signals["ring_tz_nm"][w].mean()
        self.assertAlmostEqual(-ring * run.summary["omega_rad_s"], run.summary["p_dem_ring_w"],
                               delta=0.02 * abs(run.summary["p_dem_ring_w"]))
        self.assertEqual(run.warnings, list(run.summary["warnings"]) + list(run.analysis.get("warnings", [])))
        with self.assertRaises(ValueError):
            run.sheet(name, "XX")
        with self.assertRaises(KeyError) as e:
            run.signals["no_such_column"]
        self.assertIn("signals.csv", str(e.exception))

    def test_the_study_sweep(self):
        sw = millsense.read_sweep(os.path.join(ROOT, "docs", "results", "setupd100"))
        self.assertEqual(len(sw.summary), 81)
        self.assertEqual(len(sw.cases), 81)
        speeds = sorted(set(sw.summary["speed_frac"]))
        self.assertEqual(len(speeds), 9)
        self.assertTrue(all(p > 0 for p in sw.summary["p_dem_mill_w"]))

    def test_a_comparison(self):
        c = millsense.read_compare(os.path.join(ROOT, "docs", "results", "liner-quick-alpha10"))
        self.assertGreaterEqual(len(c.runs), 2)
        self.assertIn("p_dem_ring_w", c.runs.columns)
        self.assertIn("runs", c.result)

    def test_csv_reader_rules(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "t.csv")
            with open(p, "w") as f:
                f.write("# a comment\nt_s,x,label\n1,2,a\n3,,b\n5,6")  # an empty field, a cut last line
            t = millsense.read_csv(p)
            self.assertEqual(t.comments, ["a comment"])
            self.assertEqual(len(t), 2)
            self.assertTrue(math.isnan(t["x"][1]))
            self.assertEqual(list(t["label"]), ["a", "b"])
            with open(p, "w") as f:
                f.write("t_s,x\n1,2,3\n")
            with self.assertRaises(ValueError) as e:
                millsense.read_csv(p)
            self.assertIn("t.csv:2", str(e.exception))
            # a gzipped table (a collected condition's front_particles.csv.gz) reads the same way
            import gzip
            with gzip.open(p + ".gz", "wt") as f:
                f.write("# kept\nx_m,speed_m_s\n0.1,2\n-0.3,4\n")
            t = millsense.read_csv(p + ".gz", ["x_m", "speed_m_s"])
            self.assertEqual(list(t["speed_m_s"]), [2.0, 4.0])
            self.assertEqual(t.comments, ["kept"])
        with self.assertRaises(FileNotFoundError):
            millsense.read_run("/nonexistent/run")


if __name__ == "__main__":
    unittest.main()
