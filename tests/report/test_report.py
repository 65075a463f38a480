#!/usr/bin/env python3
"""Tests of `millsense report` (registered with ctest by CMakeLists.txt).

A synthetic run folder (run_fixture.py) is analysed by the real `millsense
analyze`, so the report reads the analysis files as the analysis writes them;
a fake sweep folder is built from copies of it with modified summary values.

    python3 tests/report/test_report.py --millsense BUILD/millsense [ReportTest.test_run_report]

Exit status 77 (ctest: skipped) when the only selected test was skipped.
"""

import argparse
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run_fixture  # noqa: E402

MILLSENSE = None  # set by main()
RUN_FIGURES = ["fig11_local_forces", "fig12_pulses", "fig13_decomposition", "fig15_torques",
               "fig21_average_forces", "fig24_front_view"]
SWEEP_FIGURES = ["fig25ab_power_torque", "fig25cd_face_torques", "fig_power_by_face", "fig_power_models", "fig_load_shape",
                 "fig25ef_normal_forces", "fig_power_map", "fig16a_diff_forces_dem", "fig26_front_views"]
SUMMARY_COLUMNS = ["speed_frac", "omega_rad_s", "fill_frac", "load_mass_kg", "ball_count", "p_dem_ring_w",
                   "p_dem_covers_w", "p_dem_mill_w", "p_forces_w", "diff_forces_dem_pct", "t_ff_nm", "t_al_nm",
                   "t_bf_nm", "t_tf_nm", "toe_deg", "shoulder_deg", "energy_balance_rel_err", "wall_s",
                   "p_morrell_net_w", "p_bond_pinion_w"]
PNG_300_DPI_PX_PER_M = round(300 / 0.0254)  # the pHYs chunk stores pixels per metre


def millsense(*args, env=None):
    e = dict(os.environ)
    e.update(env or {})
    return subprocess.run([MILLSENSE, *args], capture_output=True, text=True, env=e, timeout=300)


def png_px_per_m(path):
    with open(path, "rb") as f:
        data = f.read()
    i = data.find(b"pHYs")
    return int.from_bytes(data[i + 4:i + 8], "big") if i >= 0 else None


class ReportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="millsense-report-test-")
        cls.run_dir = os.path.join(cls.tmp, "run")
        run_fixture.make_run(cls.run_dir)
        r = millsense("analyze", cls.run_dir)
        if r.returncode != 0:
            raise RuntimeError(f"millsense analyze failed on the fixture:\n{r.stdout}\n{r.stderr}")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def report(self, folder, expect_ok=True):
        r = millsense("report", folder)
        if expect_ok:
            self.assertEqual(r.returncode, 0, f"report failed:\n{r.stdout}\n{r.stderr}")
        return r

    def assert_figures(self, folder, names):
        out = os.path.join(folder, "report")
        index_path = os.path.join(out, "index.html")
        self.assertTrue(os.path.isfile(index_path))
        with open(index_path, encoding="utf-8") as f:
            index = f.read()
        for name in names:
            for ext in (".png", ".svg"):
                path = os.path.join(out, name + ext)
                self.assertTrue(os.path.isfile(path), f"{path} missing")
                self.assertGreater(os.path.getsize(path), 1000, f"{path} is (nearly) empty")
                self.assertIn(f'href="{name}{ext}"', index, f"index.html does not link {name}{ext}")
            self.assertIn(f'<img src="{name}.png"', index)
            self.assertEqual(png_px_per_m(os.path.join(out, name + ".png")), PNG_300_DPI_PX_PER_M,
                             f"{name}.png is not 300 dpi")
            with open(os.path.join(out, name + ".svg"), encoding="utf-8") as f:
                head = f.read(2000)
            self.assertIn("<svg", head)
        self.assertNotIn("Not drawn", index)
        return index

    def test_run_report(self):
        run = os.path.join(self.tmp, "run_copy")
        shutil.copytree(self.run_dir, run)
        r = self.report(run)
        self.assertIn("7 figures, 0 skipped, 0 failed", r.stdout)
        index = self.assert_figures(run, RUN_FIGURES)
        # the animation of the window's first revolution: one frame per VTK frame, shown on the page
        from PIL import Image
        with Image.open(os.path.join(run, "report", "anim_window_revolution.gif")) as im:
            self.assertEqual(im.n_frames, 13)
        self.assertIn('<img src="anim_window_revolution.gif"', index)
        # The power table carries the summary's and the analysis' powers.
        with open(os.path.join(run, "summary.json")) as f:
            p_ring = json.load(f)["p_dem_ring_w"]
        self.assertIn("P_DEM,Ring", index)
        self.assertIn(f"{p_ring:.4g}", index)
        self.assertIn("diff_Forces,DEM", index)
        self.assertIn("standard error of P_DEM,Ring (batch means of signals.csv)", index)
        # summary_errors.csv: the run's one row, the summary's means beside their standard errors
        self.assertIn('href="summary_errors.csv"', index)
        with open(os.path.join(run, "report", "summary_errors.csv")) as f:
            errs = list(csv.DictReader(f))
        self.assertEqual(len(errs), 1)
        self.assertAlmostEqual(float(errs[0]["p_dem_ring_w"]), p_ring, delta=1e-8 * abs(p_ring))
        se = float(errs[0]["p_dem_ring_stderr_w"])
        self.assertTrue(0 < se < abs(p_ring))
        self.assertIn(f"{se:.4g}", index)  # the same number as the power table's
        # every link and image of the page resolves to a file (the run's own files among them)
        for ref in re.findall(r'(?:href|src)="([^"#]+)"', index):
            self.assertTrue(os.path.isfile(os.path.join(run, "report", ref)), ref)
        self.assertIn('href="../summary.json"', index)
        # figures show at their printed width (96 CSS px per inch at 300 dpi): double-column 7 in = 672 px,
        # less the tight bounding box's trim
        width = int(re.search(r'<img src="fig21_average_forces.png" width="(\d+)"', index).group(1))
        self.assertTrue(600 <= width <= 680, width)
        self.assertIn('href="../signals.csv"', index)

    def figures(self, folder, sweep=False, names=None):
        """The report's figures as matplotlib objects: the figure functions of report_run (or report_sweep)
        called in this process with save_figure replaced, so a test reads the lines each panel plots;
        names: other figure functions of the module than the default ones."""
        src = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                           "src", "report")
        if src not in sys.path:
            sys.path.insert(0, src)
        import report_run
        import report_style
        import report_sweep
        drawn = {}

        def keep(fig, out_dir, name):
            drawn[name] = fig
            return [name + ".png"]
        saved = report_style.save_figure
        report_style.save_figure = keep
        try:
            if sweep:
                ctx = report_sweep.SweepContext(folder)
                funcs = (report_sweep.fig25ab_power_torque, report_sweep.fig25cd_face_torques)
            else:
                ctx = report_run.RunContext(folder)
                funcs = (report_run.fig11_local_forces, report_run.fig12_pulses, report_run.fig15_torques,
                         report_run.fig21_average_forces)
            module = report_sweep if sweep else report_run
            for f in [getattr(module, n) for n in names] if names else funcs:
                f(ctx, self.tmp)
        finally:
            report_style.save_figure = saved
        return drawn

    def test_run_figures_plot_the_fixtures_forces(self):
        """What the run report draws, read back from the figures: the fixture's closed-form face forces
        (raised-cosine bumps against each face's angle, run_fixture.PROFILES, built without the
        analysis' code) come back through `millsense analyze` and the figure functions."""
        import numpy as np
        drawn = self.figures(self.run_dir)
        with open(os.path.join(self.run_dir, "analysis", "analysis.json")) as f:
            analysis = json.load(f)

        # Fig. 21: each face's average normal and parallel force against its angle. The average pools
        # the window's whole pulses (2 sensors x 3: the window's 4 revolutions less the partial pulses
        # at its ends) of noise sigma 0.5 N (normal), 0.2 N (parallel) into 0.5-degree bins of about
        # one sample each (400 samples per revolution): sigma / sqrt(6) = 0.20 / 0.08 N; 5 sigma, plus
        # 2 % of the peak for the bins' interpolation of the bump.
        n_pulses = analysis["n_pulses"]
        self.assertEqual(n_pulses, 6)
        fig = drawn["fig21_average_forces"]
        panels = {ax.get_title().split("(")[-1].rstrip(")"): ax for ax in fig.axes if ax.get_title()}
        self.assertEqual(sorted(panels), ["AL", "BF", "FF", "TF"])
        for face, ax in panels.items():
            normal, parallel = ax.get_lines()[0], ax.get_lines()[1]
            for line, profile, sigma in ((normal, run_fixture.PROFILES[face][0], 0.5),
                                         (parallel, run_fixture.PROFILES[face][1], 0.2)):
                theta = np.asarray(line.get_xdata(), float)
                expect = run_fixture.bump(np.radians(theta), *profile)
                err = np.max(np.abs(np.asarray(line.get_ydata(), float) - expect))
                self.assertLess(err, 5 * sigma / math.sqrt(n_pulses) + 0.02 * abs(profile[2]),
                                f"{face}: {line.get_label()} is {err:.3f} N off the fixture's profile")

        # Fig. 11: the first sensor's front-face forces in its local frame (eqs. 12-17), against time;
        # minus the fixture's bump at the face's angle they are the fixture's noise
        g = run_fixture.GEOMETRY
        theta0 = math.radians(run_fixture.SENSORS[0]["theta0_deg"])
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            omega = json.load(f)["omega_rad_s"]
        off = run_fixture.face_offsets_rad(g)["FF"]
        axes = drawn["fig11_local_forces"].axes
        for ax, profile, sigma in ((axes[0], run_fixture.PROFILES["FF"][0], 0.5),
                                   (axes[1], run_fixture.PROFILES["FF"][1], 0.2)):
            line = ax.get_lines()[0]
            t = np.asarray(line.get_xdata(), float)
            resid = np.asarray(line.get_ydata(), float) - run_fixture.bump(theta0 + off + omega * t, *profile)
            # the samples' own noise: mean within 4 standard errors of 0, spread within 10 % of sigma
            self.assertLess(abs(np.mean(resid)), 4 * sigma / math.sqrt(len(t)))
            self.assertAlmostEqual(np.std(resid), sigma, delta=0.1 * sigma)

        # Fig. 12: the average pulse drawn over the pulses is their mean, angle by angle
        for ax in drawn["fig12_pulses"].axes:
            lines = ax.get_lines()
            pulses = np.array([ln.get_ydata() for ln in lines[:-1]], float)
            self.assertEqual(len(pulses), n_pulses)
            avg = lines[-1]
            self.assertEqual(avg.get_label(), "average pulse")
            mean = np.interp(np.asarray(avg.get_xdata(), float), np.asarray(lines[0].get_xdata(), float),
                             np.nanmean(pulses, axis=0))
            np.testing.assert_allclose(np.asarray(avg.get_ydata(), float), mean, atol=1e-6)

        # Fig. 15 (b): each face's dashed mean is analysis.json's torque, and the drawn series averages to it
        ax = drawn["fig15_torques"].axes[1]
        for face in ("FF", "AL", "BF", "TF"):
            series = next(ln for ln in ax.get_lines() if ln.get_label().startswith(f"$T_{{{face}}}$"))
            mean = analysis[f"t_{face.lower()}_nm"]
            self.assertIn(f"mean {mean:.1f} N m", series.get_label())
            y = np.asarray(series.get_ydata(), float)
            self.assertAlmostEqual(float(np.mean(y)), mean, delta=0.02 * max(abs(mean), 0.5))

    def test_run_report_lists_the_warnings_first(self):
        """Every warning of the run, the simulation's and the analysis', in one box above the figures."""
        run = os.path.join(self.tmp, "run_warned")
        shutil.copytree(self.run_dir, run)
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        s["warnings"] = ["energy balance +4.0 % over the analysis window: beyond 3 %"]
        with open(os.path.join(run, "summary.json"), "w") as f:
            json.dump(s, f)
        self.report(run)
        with open(os.path.join(run, "report", "index.html")) as f:
            index = f.read()
        self.assertIn("Warnings (", index)
        self.assertIn("simulate: energy balance +4.0 % over the analysis window: beyond 3 %", index)
        self.assertLess(index.index("Warnings ("), index.index("Power and energy"))

    def make_sweep(self, root, speeds, fills, missing_case=None):
        """cases/<name>/ from copies of the run, summary.csv shaped like the paper's trends."""
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            base = json.load(f)
        omega_c = base["critical_speed_rad_s"]
        rows = []
        for fill in fills:
            for speed in speeds:
                name = f"s{round(100 * speed)}_f{round(100 * fill)}"
                case = os.path.join(root, "cases", name)
                if (speed, fill) != missing_case:
                    shutil.copytree(self.run_dir, case, ignore=shutil.ignore_patterns("signals.csv", "report"))
                    with open(os.path.join(case, "summary.json")) as f:
                        s = json.load(f)
                    s.update(speed_frac=speed, fill_frac=fill, omega_rad_s=speed * omega_c)
                    with open(os.path.join(case, "summary.json"), "w") as f:
                        json.dump(s, f)
                    with open(os.path.join(case, "DONE"), "w") as f:  # finished, as the sweep marks it
                        f.write("{}")
                    # Scale the average forces so the curves differ from case to case.
                    path = os.path.join(case, "analysis", "average_forces.csv")
                    with open(path) as f:
                        lines = f.read().splitlines()
                    k = speed / 0.75 * fill / 0.30
                    with open(path, "w") as f:
                        f.write(lines[0] + "\n")
                        for line in lines[1:]:
                            v = [float(x) for x in line.split(",")]
                            f.write(",".join([f"{v[0]:g}"] + [f"{k * x:.6g}" for x in v[1:]]) + "\n")
                p = 300 * fill / 0.3 * (1 - 2.5 * (speed - 0.8) ** 2)  # rises to 80 %, then falls
                omega = speed * omega_c
                row = dict(speed_frac=speed, omega_rad_s=omega, fill_frac=fill, load_mass_kg=185 * fill,
                           ball_count=int(40000 * fill), p_dem_ring_w=p, p_dem_covers_w=0.3 * p,
                           p_dem_mill_w=1.3 * p, p_forces_w=0.98 * p, diff_forces_dem_pct=2.0 * speed,
                           t_ff_nm=1.4 * p / omega, t_al_nm=0.0, t_bf_nm=-0.45 * p / omega, t_tf_nm=0.05 * p / omega,
                           toe_deg=230.0, shoulder_deg=50.0 + 20 * speed, energy_balance_rel_err=0.002, wall_s=600,
                           p_morrell_net_w=1.1 * p, p_bond_pinion_w=1.5 * p)
                if (speed, fill) == missing_case:
                    row.update(p_dem_ring_w="nan", diff_forces_dem_pct="nan")  # a failed case
                rows.append(row)
        with open(os.path.join(root, "summary.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=SUMMARY_COLUMNS)
            w.writeheader()
            w.writerows(rows)

    def test_sweep_report(self):
        sweep = os.path.join(self.tmp, "sweep")
        speeds = [0.55, 0.65, 0.75, 0.85, 0.95]
        self.make_sweep(sweep, speeds, [0.30, 0.35], missing_case=(0.65, 0.30))
        for speed in speeds:  # the 35 % cases get signals: their ring power gets a standard error
            shutil.copy(os.path.join(self.run_dir, "signals.csv"),
                        os.path.join(sweep, "cases", f"s{round(100 * speed)}_f35"))
        r = self.report(sweep)
        self.assertIn("9 figures, 0 skipped, 0 failed", r.stdout)
        index = self.assert_figures(sweep, SWEEP_FIGURES)
        self.assertIn("Summary table", index)
        self.assertIn("cases/s95_f35/", index)  # link to each case folder
        self.assertNotIn("nearest fill", index)  # 35 % is present
        # Figs. 25 a-d read back: one curve per fill through the summary's values at its finished speeds
        # (the fixture's parabola for the ring power, P / omega for the torque, 1.4 P / omega for T_FF),
        # the failed 65 % / 30 % condition's missing ring power left out
        import numpy as np
        drawn = self.figures(sweep, sweep=True)
        with open(os.path.join(self.run_dir, "summary.json")) as f:
            omega_c = json.load(f)["critical_speed_rad_s"]
        power = lambda sp, fl: 300 * fl / 0.3 * (1 - 2.5 * (sp - 0.8) ** 2)  # noqa: E731
        expect = {"a": lambda sp, fl: power(sp, fl), "b": lambda sp, fl: power(sp, fl) / (sp * omega_c),
                  "c": lambda sp, fl: 1.4 * power(sp, fl) / (sp * omega_c),
                  "d": lambda sp, fl: -0.45 * power(sp, fl) / (sp * omega_c)}
        axes = drawn["fig25ab_power_torque"].axes[:2] + drawn["fig25cd_face_torques"].axes[:2]
        for ax, letter in zip(axes, "abcd"):
            curves = {ln.get_label(): ln for ln in ax.get_lines() if ln.get_label() in ("30 %", "35 %")}
            self.assertEqual(sorted(curves), ["30 %", "35 %"], letter)
            for label, line in curves.items():
                fill = float(label.split()[0]) / 100
                x = np.asarray(line.get_xdata(), float)
                # the failed condition's row has no ring power (NaN) but its face torques
                want = [55, 75, 85, 95] if fill == 0.30 and letter in "ab" else [55, 65, 75, 85, 95]
                np.testing.assert_allclose(x, want, err_msg=f"({letter}) {label}: speeds")
                np.testing.assert_allclose(np.asarray(line.get_ydata(), float),
                                           [expect[letter](v / 100, fill) for v in x], rtol=1e-9,
                                           err_msg=f"({letter}) {label}")
        # findings: the fixture's power is 300 (fill/0.3) (1 - 2.5 (s - 0.8)^2), a parabola peaking at 80 %;
        # its torque P/omega falls over the whole range, so its maximum is the 55 % edge
        self.assertIn("Findings: power and torque vs speed", index)
        # every condition's average forces in one file, 2-degree bins that keep each curve's mean over the turn
        self.assertIn("average_forces_all.csv", index)
        with open(os.path.join(sweep, "report", "average_forces_all.csv")) as f:
            all_rows = list(csv.DictReader(f))
        case = os.path.join(sweep, "cases", "s75_f35", "analysis", "average_forces.csv")
        with open(case) as f:
            native = list(csv.DictReader(f))
        mine = [r for r in all_rows if r["speed_frac"] == "0.75" and r["fill_frac"] == "0.35"]
        bin_deg = float(native[1]["theta_deg"]) - float(native[0]["theta_deg"])
        self.assertEqual(len(mine), round(len(native) * bin_deg / 2.0))
        self.assertEqual(len(all_rows), 9 * len(mine))  # the 9 finished cases of the 10 conditions
        self.assertAlmostEqual(float(mine[1]["theta_deg"]) - float(mine[0]["theta_deg"]), 2.0, places=9)
        for col in ("FN_FF", "FN_BF"):
            native_mean = sum(float(r[col]) for r in native) / len(native)
            self.assertAlmostEqual(sum(float(r[col]) for r in mine) / len(mine), native_mean,
                                   delta=1e-3 * abs(native_mean))  # 4 significant digits per bin
        with open(os.path.join(sweep, "report", "findings.json")) as f:
            found = json.load(f)
        by_fill = {r["fill_pct"]: r for r in found["per_fill"]}
        f35 = by_fill[35]
        self.assertAlmostEqual(f35["power_peak_speed_pct"], 80.0, places=6)
        self.assertAlmostEqual(f35["power_peak_w"], 350.0, places=6)
        self.assertTrue(f35["power_peak_interior"])
        # the mill's power is 1.3 times the ring's: the same peak, 455 W, over 185 x 0.35 kg of load
        self.assertAlmostEqual(f35["mill_power_peak_speed_pct"], 80.0, places=6)
        self.assertAlmostEqual(f35["mill_power_peak_w"], 455.0, places=6)
        self.assertTrue(f35["mill_power_peak_interior"])
        self.assertAlmostEqual(f35["mill_specific_power_peak_w_per_kg"], 455.0 / (185 * 0.35), places=9)
        self.assertAlmostEqual(f35["power_fall_peak_to_top_speed_pct"], 100 * 2.5 * 0.15 ** 2, places=6)
        # The 35 % cases have standard errors (the same signals, blocks cut by each case's own speed);
        # the fall is from the largest sample (75 %, tied with 85 %: the first) to 95 %:
        # 350 * 2.5 * (0.15^2 - 0.05^2) = 17.5 W, its error the two samples' in quadrature.
        se = f35["power_stderr_w"]
        self.assertEqual(len(se), 5)
        self.assertTrue(all(v > 0 for v in se))
        self.assertAlmostEqual(f35["power_fall_largest_to_top_speed_w"], 17.5, places=9)
        fall_se = (se[2] ** 2 + se[4] ** 2) ** 0.5
        self.assertAlmostEqual(f35["power_fall_stderr_w"], fall_se, places=12)
        self.assertAlmostEqual(f35["power_fall_in_stderrs"], 17.5 / fall_se, places=9)
        self.assertIsNone(by_fill[30]["power_fall_stderr_w"])  # no signals there
        self.assertIsNone(f35["torque_peak_above_neighbours_in_stderrs"])  # the torque's largest is the edge
        self.assertIn("abs_t_bf_slope_above_70_stderr_nm_per_pct", f35)
        self.assertEqual(len(f35["torque_stderr_nm"]), 5)
        self.assertAlmostEqual(f35["torque_peak_speed_pct"], 55.0, places=9)
        self.assertFalse(f35["torque_peak_interior"])
        # 30 %: the failed 65 % case is left out, the peak still comes from its finite neighbours
        self.assertEqual(by_fill[30]["speeds_pct"], [55, 75, 85, 95])
        self.assertAlmostEqual(by_fill[30]["power_peak_speed_pct"], 80.0, places=6)
        # |T_BF| = 0.45 P/omega: its slopes are those of the fixture's torque magnitude, finite on both ranges
        self.assertLess(f35["abs_t_bf_slope_above_70_nm_per_pct"], 0)  # falls with the torque here
        self.assertIsNotNone(f35["abs_t_ff_slope_55_70_nm_per_pct"])
        self.assertEqual(found["back_face_arc"]["fill_pct"], 35)
        self.assertEqual(len(found["back_face_arc"]["by_speed"]), 5)
        arc = found["back_face_arc"]["by_speed"][0]
        self.assertGreater(arc["mean_fn_bf_stderr_n"], 0)  # from the pooled pulses of pulses_BF.csv
        self.assertLess(arc["mean_fn_bf_stderr_n"], arc["mean_fn_bf_n"])
        # the fixture scales one run's average forces by speed: the same loaded interval, a force
        # growing in proportion
        ff = found["front_face_interval"]["by_speed"]
        self.assertEqual(len(ff), 5)
        self.assertEqual(len({r["loaded_width_deg"] for r in ff}), 1)
        self.assertAlmostEqual(ff[4]["mean_fn_ff_loaded_n"] / ff[0]["mean_fn_ff_loaded_n"], 0.95 / 0.55, places=4)
        self.assertGreater(ff[0]["loaded_width_deg"], 0)
        # load shape at 35 %: the summary's angles per speed (the fixture has no impact_deg column)
        shape = found["load_shape"]
        self.assertEqual(shape["fill_pct"], 35)
        self.assertEqual([r["speed_pct"] for r in shape["by_speed"]], [55, 65, 75, 85, 95])
        self.assertAlmostEqual(shape["by_speed"][4]["shoulder_deg"], 50 + 20 * 0.95, places=9)
        self.assertIsNone(shape["by_speed"][0]["impact_above_toe_deg"])
        self.assertIn("Where the cataract lands, 35 % fill", index)  # load shape beside F_N,BF on the arc
        # summary_errors.csv: the summary's rows with the same standard errors as the findings
        self.assertIn('href="summary_errors.csv"', index)
        with open(os.path.join(sweep, "report", "summary_errors.csv")) as f:
            errs = list(csv.DictReader(f))
        self.assertEqual(len(errs), 10)  # one per summary row (5 x 2 conditions)
        self.assertEqual(list(errs[0])[:4], ["speed_frac", "fill_frac", "p_dem_ring_w", "p_dem_ring_stderr_w"])
        e35 = sorted((r for r in errs if float(r["fill_frac"]) == 0.35), key=lambda r: float(r["speed_frac"]))
        for row, want in zip(e35, se):
            self.assertAlmostEqual(float(row["p_dem_ring_stderr_w"]), want, places=6)
        self.assertTrue(all(r["p_dem_ring_stderr_w"] == "nan" for r in errs if float(r["fill_frac"]) == 0.30))
        self.assertEqual(list(errs[0])[-3:], ["ring_covers_block_corr", "p_dem_ring_block_lag1_corr",
                                              "p_dem_mill_block_lag1_corr"])
        self.assertTrue(all(r["ring_covers_block_corr"] == "nan" for r in e35))  # the fixture's covers carry 0
        self.assertIn("error_check", json.load(open(os.path.join(sweep, "report", "findings.json"))))

    def test_missing_inputs(self):
        """Only summary.json and signals.csv: figures needing more are skipped with a note, no crash."""
        run = os.path.join(self.tmp, "bare_run")
        os.makedirs(run)
        for f in ("summary.json", "signals.csv"):
            shutil.copy(os.path.join(self.run_dir, f), run)
        r = self.report(run)
        self.assertIn("1 figures, 6 skipped, 0 failed", r.stdout)  # the animation too: no vtk frames
        with open(os.path.join(run, "report", "index.html"), encoding="utf-8") as f:
            index = f.read()
        self.assertEqual(index.count("Not drawn"), 6)
        self.assertIn("particles.pvd: no such file", index)
        self.assertIn("pulses_FF.csv: no such file", index)
        self.assertTrue(os.path.isfile(os.path.join(run, "report", "fig11_local_forces.png")))
        # A sweep whose 35 % fill is absent and whose summary.csv lacks a column: figures say so.
        sweep = os.path.join(self.tmp, "odd_sweep")
        self.make_sweep(sweep, [0.65, 0.85], [0.25, 0.45])
        with open(os.path.join(sweep, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        with open(os.path.join(sweep, "summary.csv"), "w", newline="") as f:
            cols = [c for c in SUMMARY_COLUMNS if c != "diff_forces_dem_pct"]
            w = csv.DictWriter(f, fieldnames=cols, extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
        os.remove(os.path.join(sweep, "cases", "s65_f25", "vtk", "particles_final.vtp"))
        r = self.report(sweep)
        self.assertIn("8 figures, 1 skipped, 0 failed", r.stdout)
        with open(os.path.join(sweep, "report", "index.html"), encoding="utf-8") as f:
            index = f.read()
        self.assertIn("no fill has an interior power peak", index)  # two speeds per fill: the map, no peaks
        self.assertIn("missing column(s) diff_forces_dem_pct", index)
        self.assertIn("the nearest fill, 25 %, is shown", index)
        self.assertIn("s65_f25: ", index)  # the front view without its particle file
        # ... is left out, not drawn as an empty panel beside the others (a restored study's conditions)
        fig = self.figures(sweep, sweep=True, names=["fig26_front_views"])["fig26_front_views"]
        panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]  # the old code kept an empty one
        self.assertEqual([ax.get_title() for ax in panels], ["85 % speed"])
        import report_sweep  # the ticks follow the mill's size: +-0.4 m on SetupD100, +-2 m on a 5.5 m mill
        self.assertEqual(report_sweep.front_view_ticks(0.4725), [-0.4, 0.0, 0.4])
        self.assertEqual(report_sweep.front_view_ticks(2.69), [-2.0, 0.0, 2.0])
        self.assertEqual(list(panels[0].get_xticks()), report_sweep.front_view_ticks(0.4725))
        # an industrial mill's powers and torques in kW and kN m, SetupD100's in W and N m
        self.assertEqual(report_sweep.kilo_unit("power (W)", [2.8e5, math.nan]), (1e3, "power (kW)"))
        self.assertEqual(report_sweep.kilo_unit("torque (N m)", [-1.4e4]), (1e3, "torque (kN m)"))
        self.assertEqual(report_sweep.kilo_unit("torque (N m)", [97.4]), (1.0, "torque (N m)"))
        self.assertEqual(report_sweep.kilo_unit("toe (deg)", [2.4e4]), (1.0, "toe (deg)"))
        # A finished case whose summary.json is unreadable is listed, not dropped in silence.
        with open(os.path.join(sweep, "cases", "s65_f45", "summary.json"), "w") as f:
            f.write("{broken")
        r = self.report(sweep)
        with open(os.path.join(sweep, "report", "index.html"), encoding="utf-8") as f:
            index = f.read()
        self.assertIn("Finished cases left out", index)
        self.assertIn("s65_f45: ", index)
        self.assertIn("s65_f45", r.stderr)

    def test_errors_surface(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        r = millsense("report", empty)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("neither a run folder", r.stderr)
        self.assertIn("millsense: error: report of", r.stderr)
        r = millsense("report", os.path.join(self.tmp, "no-such-folder"))
        self.assertNotEqual(r.returncode, 0)
        r = millsense("report", self.run_dir, "--kind", "sweep")  # a run folder: said, not an empty page
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("this is a run folder", r.stderr)
        r = millsense("report", self.run_dir, env={"MILLSENSE_PYTHON": "/nonexistent/python3"})
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("cannot start the report interpreter '/nonexistent/python3'", r.stderr)
        crash = os.path.join(self.tmp, "crash.py")
        with open(crash, "w") as f:
            f.write("raise SystemExit('boom: the script failed')\n")
        r = millsense("report", self.run_dir, "--script", crash)
        self.assertEqual(r.returncode, 1)
        self.assertIn("boom: the script failed", r.stderr)
        self.assertIn("exited with status 1", r.stderr)
        r = millsense("report", self.run_dir, env={"MILLSENSE_REPORT_SCRIPT": "/nonexistent/x.py"})
        self.assertIn("MILLSENSE_REPORT_SCRIPT /nonexistent/x.py: no such file", r.stderr)

    def test_compare(self):
        """Two runs of which the second changes a lifter angle: the table, the changes, the figures."""
        root = os.path.join(self.tmp, "compare")
        base, variant = os.path.join(root, "base"), os.path.join(root, "variant")
        for d, angle, density, out in ((base, 30.0, 7850.0, "a"), (variant, 20.0, 7800.0, "b")):
            shutil.copytree(self.run_dir, d, ignore=shutil.ignore_patterns("report"))
            with open(os.path.join(d, "case.resolved.toml"), "w") as f:
                f.write(f'[mill.lifter]\nfront_face_angle_deg = {angle}\nheight_m = 0.034\n'
                        f'[output]\ndir = "{out}"\n[[materials]]\nname = "steel"\ndensity_kg_m3 = {density}\n'
                        '[[interactions]]\nmaterials = ["steel", "steel"]\nrestitution = 0.91\n')
        path = os.path.join(variant, "summary.json")
        with open(path) as f:
            s = json.load(f)
        s["p_dem_ring_w"] += 5.0
        with open(path, "w") as f:
            json.dump(s, f)
        path = os.path.join(variant, "analysis", "analysis.json")
        with open(path) as f:
            a = json.load(f)
        a["p_forces_w"] *= 1.10
        with open(path, "w") as f:
            json.dump(a, f)
        path = os.path.join(variant, "analysis", "average_forces.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        col = lines[0].split(",").index("FN_BF")
        with open(path, "w") as f:
            f.write(lines[0] + "\n")
            for line in lines[1:]:
                v = line.split(",")
                v[col] = repr(2 * float(v[col]))
                f.write(",".join(v) + "\n")

        out = os.path.join(root, "cmp")
        r = millsense("compare", base, variant, "--out", out, "--label", "baseline", "--label", "alpha20")
        self.assertEqual(r.returncode, 0, f"compare failed:\n{r.stdout}\n{r.stderr}")
        self.assertIn("3 figures, 0 skipped, 0 failed", r.stdout)
        with open(os.path.join(out, "compare.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([x["label"] for x in rows], ["baseline", "alpha20"])
        for c in ("run_dir", "p_dem_ring_w", "p_dem_ring_stderr_w", "p_forces_w", "t_ff_nm", "t_bf_nm",
                  "fn_bf_peak_n", "fn_ff_loaded_arc_deg", "fn_tf_mean_n"):
            self.assertIn(c, rows[0])
        self.assertAlmostEqual(float(rows[1]["fn_bf_peak_n"]) / float(rows[0]["fn_bf_peak_n"]), 2.0, places=6)
        self.assertAlmostEqual(float(rows[1]["fn_bf_mean_n"]) / float(rows[0]["fn_bf_mean_n"]), 2.0, places=6)
        self.assertEqual(rows[1]["fn_ff_peak_n"], rows[0]["fn_ff_peak_n"])
        # the page's quantities table: the paper's names with a unit column, not the CSV's keys
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            page = f.read()
        self.assertIn("<th>quantity</th><th>unit</th>", page)
        self.assertIn("<td>standard error of P_DEM,Ring</td><td>W</td>", page)
        self.assertIn("<td>F_N,BF peak</td><td>N</td>", page)
        for raw in ("<td>t_ff_nm</td>", "<td>p_forces_batch_stderr_w</td>"):
            self.assertNotIn(raw, page)
        with open(os.path.join(out, "compare.json")) as f:
            cmp = json.load(f)
        # Output keys are not differences of the simulated case; array tables are keyed by name.
        self.assertEqual(cmp["case_differences"], {"materials[steel].density_kg_m3": [7850.0, 7800.0],
                                                   "mill.lifter.front_face_angle_deg": [30.0, 20.0]})
        ch = cmp["changes_vs_baseline"][0]
        self.assertAlmostEqual(ch["p_forces_w"]["change_pct"], 10.0, places=9)
        # Both runs carry the same signals: equal standard errors, combined in quadrature.
        se = [r["p_dem_ring_stderr_w"] for r in cmp["runs"]]
        self.assertGreater(se[0], 0)
        self.assertAlmostEqual(se[0], se[1], places=12)
        self.assertAlmostEqual(ch["p_dem_ring_w"]["change"], 5.0, places=9)
        self.assertAlmostEqual(ch["p_dem_ring_w"]["stderr"], se[0] * 2 ** 0.5, places=9)
        self.assertEqual(ch["p_dem_ring_w"]["significant"], 5.0 > 2 * 2 ** 0.5 * se[0])
        for key in ("p_dem_covers_stderr_w", "p_dem_mill_stderr_w", "t_ff_stderr_nm", "t_bf_stderr_nm"):
            self.assertIn(key, cmp["runs"][0])
        for name in ("compare_face_forces", "compare_power_torque", "compare_front_views"):
            for ext in (".png", ".svg"):
                self.assertGreater(os.path.getsize(os.path.join(out, name + ext)), 1000)
            self.assertEqual(png_px_per_m(os.path.join(out, name + ".png")), PNG_300_DPI_PX_PER_M)
        with open(os.path.join(out, "index.html"), encoding="utf-8") as f:
            index = f.read()
        self.assertIn("mill.lifter.front_face_angle_deg", index)
        self.assertNotIn("Not drawn", index)
        # An earlier comparison is replaced (its figures this one does not draw go); a run folder or other
        # content never is.
        stale = os.path.join(out, "compare_old_figure.png")
        with open(stale, "w") as f:
            f.write("x")
        r = millsense("compare", base, variant, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(stale))
        before = sorted(os.listdir(variant))
        r = millsense("compare", base, variant, "--out", variant)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("is one of the runs", r.stderr)
        other = os.path.join(root, "other")
        os.makedirs(other)
        with open(os.path.join(other, "notes.txt"), "w") as f:
            f.write("mine")
        r = millsense("compare", base, variant, "--out", other)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("holds something other than a comparison", r.stderr)
        self.assertEqual(os.listdir(other), ["notes.txt"])
        self.assertEqual(sorted(os.listdir(variant)), before)
        # A run that was not analysed, and labels that do not match the runs.
        bare = os.path.join(root, "bare")
        os.makedirs(bare)
        shutil.copy(os.path.join(self.run_dir, "summary.json"), bare)
        r = millsense("compare", base, bare, "--out", os.path.join(root, "cmp2"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("the run is not analysed: run `millsense analyze", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(root, "cmp2")))  # a refused comparison leaves nothing
        # A drum of other triangles under the same file names (a CAD liner) is a difference too.
        with open(os.path.join(variant, "geometry", "ring.stl"), "ab") as f:
            f.write(b"\0")
        r = millsense("compare", base, variant, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "compare.json")) as f:
            self.assertIn("geometry/ring.stl", json.load(f)["case_differences"])
        r = millsense("compare", base, variant, "--out", os.path.join(root, "cmp3"), "--label", "one")
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("1 --label for 2 runs", r.stderr)
        twin = os.path.join(root, "x", "base")
        shutil.copytree(base, twin)
        r = millsense("compare", base, twin, "--out", os.path.join(root, "cmp4"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("run labels must differ", r.stderr)

    def test_collected_study(self):
        """A collected study (summary.csv and the report's tables, no run folders) reports the same
        findings and errors as its sweep, keeps the figures drawn from the runs, and takes a later sweep's
        conditions (scripts/study_merge.py, as scripts/collect-study.sh runs it)."""
        sweep = os.path.join(self.tmp, "collected-sweep")
        speeds = [0.55, 0.65, 0.75, 0.85, 0.95]
        self.make_sweep(sweep, speeds, [0.30, 0.35], missing_case=(0.65, 0.30))
        for speed in speeds:
            shutil.copy(os.path.join(self.run_dir, "signals.csv"),
                        os.path.join(sweep, "cases", f"s{round(100 * speed)}_f35"))
        self.report(sweep)
        study = os.path.join(self.tmp, "collected-study")
        os.makedirs(os.path.join(study, "report"))
        shutil.copy(os.path.join(sweep, "summary.csv"), study)
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
        import study_merge
        kept = study_merge.KEPT_REPORT_FILES + [f"{n}.{e}" for n in study_merge.KEPT_FIGURES for e in ("png", "svg")]
        for f in kept:
            shutil.copy(os.path.join(sweep, "report", f), os.path.join(study, "report"))
        r = self.report(study)
        self.assertIn("9 figures, 0 skipped, 0 failed", r.stdout)
        index = self.assert_figures(study, SWEEP_FIGURES)
        self.assertEqual(index.count("Not redrawn, kept from an earlier report"), 2)  # Figs. 25e-f and 26

        def read(folder, name):
            with open(os.path.join(folder, "report", name)) as f:
                return f.read()

        # the standard errors and the curves come back as they were kept: the same files, the same findings
        self.assertEqual(read(study, "summary_errors.csv"), read(sweep, "summary_errors.csv"))
        self.assertEqual(read(study, "average_forces_all.csv"), read(sweep, "average_forces_all.csv"))
        before, after = json.loads(read(sweep, "findings.json")), json.loads(read(study, "findings.json"))
        def same(a, b, where):  # the kept errors have 10 significant digits (report_io.write_csv)
            if isinstance(a, dict):
                self.assertEqual(sorted(a), sorted(b), where)
                for k in a:
                    same(a[k], b[k], f"{where}/{k}")
            elif isinstance(a, list):
                self.assertEqual(len(a), len(b), where)
                for i, (u, v) in enumerate(zip(a, b)):
                    same(u, v, f"{where}[{i}]")
            elif isinstance(a, float) and isinstance(b, float):
                self.assertAlmostEqual(a, b, delta=1e-8 * max(1.0, abs(a)), msg=where)
            else:
                self.assertEqual(a, b, where)

        for part in ("per_fill", "load_shape", "error_check", "conditions"):
            same(after[part], before[part], part)
        for part in ("back_face_arc", "front_face_interval"):  # from the runs' pulses and full curves
            self.assertTrue(after[part].pop("kept_from_earlier_report"))
            self.assertEqual(after[part], before[part])
        self.assertIn("c75-j35: 75 % speed, 35 % fill", index)  # each collected condition, by the sweep's name

        # a later sweep runs the condition that failed (65 % at 30 %): the union has it from that sweep
        later = os.path.join(self.tmp, "collected-later")
        self.make_sweep(later, [0.65], [0.30])
        with open(os.path.join(later, "sweep.json"), "w") as f:
            json.dump({"cases": [{"name": "s65_f30"}]}, f)
        staged = os.path.join(self.tmp, "collected-stage")
        study_merge.stage(later, study, staged)
        self.report(staged)
        with open(os.path.join(staged, "summary.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 10)
        row = next(r for r in rows if float(r["speed_frac"]) == 0.65 and float(r["fill_frac"]) == 0.30)
        self.assertNotEqual(row["p_dem_ring_w"], "nan")  # the later sweep's value
        merged = json.loads(read(staged, "findings.json"))
        by_fill = {r["fill_pct"]: r for r in merged["per_fill"]}
        self.assertEqual(by_fill[30]["speeds_pct"], [55, 65, 75, 85, 95])
        # the 35 % fill keeps its runs' standard errors and its kept parts
        same(by_fill[35]["power_stderr_w"], {r["fill_pct"]: r for r in before["per_fill"]}[35]["power_stderr_w"],
             "35 % power_stderr_w")
        self.assertTrue(merged["back_face_arc"]["kept_from_earlier_report"])
        # progress.json and conditions.md of the union (what collect-study.sh writes after the report)
        head = "<!-- written by scripts/collect-study.sh -->\n| speed % | fill % | balls |\n|---|---|---|\n"
        with open(os.path.join(study, "conditions.md"), "w") as f:
            f.write(head + "| 55 | 30 | 1 |\n| 95 | 35 | 2 |\n")
        with open(os.path.join(staged, "conditions.md"), "w") as f:
            f.write(head + "| 65 | 30 | 3 |\n")
        with open(os.path.join(study, "progress.json"), "w") as f:
            json.dump({"conditions_total": 10, "done": ["s55_f30"], "analyze_wall_s_sum": 5.0}, f)
        with open(os.path.join(staged, "progress.json"), "w") as f:
            json.dump({"conditions_total": 1, "done": ["s65_f30"], "analyze_wall_s_sum": 1.0, "machine": {}}, f)
        study_merge.finish(later, study, staged)
        progress = json.loads(open(os.path.join(study, "progress.json")).read())
        self.assertEqual(progress["conditions_done"], 10)
        self.assertEqual(progress["conditions_total"], 10)
        self.assertEqual(progress["done"], ["s55_f30", "s65_f30"])
        self.assertAlmostEqual(progress["simulate_wall_s_sum"], 10 * 600.0)  # summary.csv wall_s, every row
        self.assertAlmostEqual(progress["analyze_wall_s_sum"], 6.0)
        self.assertEqual(open(os.path.join(study, "conditions.md")).read(),
                         head + "| 55 | 30 | 1 |\n| 65 | 30 | 3 |\n| 95 | 35 | 2 |\n")

    def test_half_step_fills_keep_their_digit(self):
        # Table 1's fills step by 2.5 %: 27.5 % must not be labelled 28 % (nor 32.5 % 32 %)
        sweep = os.path.join(self.tmp, "sweep_half_steps")
        self.make_sweep(sweep, [0.55, 0.75, 0.95], [0.275, 0.325])
        self.report(sweep)
        with open(os.path.join(sweep, "report", "fig25ab_power_torque.svg"), encoding="utf-8") as f:
            svg = f.read()
        self.assertIn("27.5 %", svg)
        self.assertIn("32.5 %", svg)
        self.assertNotIn("28 %", svg)
        with open(os.path.join(sweep, "report", "fig16a_diff_forces_dem.svg"), encoding="utf-8") as f:
            self.assertIn(">32.5<", f.read())

    def test_compare_sweeps(self):
        """Two sweeps, condition by condition: conditions finished in only one are named and left out."""
        root = os.path.join(self.tmp, "compare_sweeps")
        a, b = os.path.join(root, "a"), os.path.join(root, "b")
        self.make_sweep(a, [0.65, 0.85], [0.25, 0.45])
        self.make_sweep(b, [0.65, 0.85], [0.25, 0.45], missing_case=(0.85, 0.45))
        for sweep in (a, b):  # signals give the wall powers their standard errors (the error-bar path)
            for name in os.listdir(os.path.join(sweep, "cases")):
                shutil.copy(os.path.join(self.run_dir, "signals.csv"), os.path.join(sweep, "cases", name))
        for name in os.listdir(os.path.join(b, "cases")):
            path = os.path.join(b, "cases", name, "summary.json")
            with open(path) as f:
                s = json.load(f)
            s["p_dem_mill_w"] += 10.0
            with open(path, "w") as f:
                json.dump(s, f)
        out = os.path.join(root, "cmp")
        r = millsense("compare", a, b, "--out", out, "--label", "old", "--label", "new")
        self.assertEqual(r.returncode, 0, f"compare failed:\n{r.stdout}\n{r.stderr}")
        self.assertIn("comparison of 2 sweeps: 2 figures, 0 skipped, 0 failed", r.stdout)
        with open(os.path.join(out, "compare.json")) as f:
            cmp = json.load(f)
        self.assertEqual(cmp["kind"], "sweeps")
        got = sorted((c["speed_frac"], c["fill_frac"]) for c in cmp["conditions"])
        self.assertEqual(got, [(0.65, 0.25), (0.65, 0.45), (0.85, 0.25)])
        for c in cmp["conditions"]:
            self.assertAlmostEqual(c["changes_vs_baseline"][0]["p_dem_mill_w"]["change"], 10.0, places=9)
            self.assertGreater(c["changes_vs_baseline"][0]["p_dem_mill_w"]["stderr"], 0)
            self.assertEqual([r["label"] for r in c["runs"]], ["old", "new"])
        self.assertEqual(len(cmp["notes"]), 1)
        self.assertIn("old: 1 finished condition(s) not finished in every sweep, left out: 85 % / 45 %",
                      cmp["notes"][0])
        with open(os.path.join(out, "compare.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 6)
        self.assertEqual(list(rows[0])[:3], ["label", "case", "run_dir"])
        for name in ("compare_sweep_changes", "compare_sweep_power"):
            self.assertEqual(png_px_per_m(os.path.join(out, name + ".png")), PNG_300_DPI_PX_PER_M)
            self.assertGreater(os.path.getsize(os.path.join(out, name + ".svg")), 1000)
        # A run and a sweep do not mix.
        r = millsense("compare", a, self.run_dir, "--out", os.path.join(root, "cmp2"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("run folders or sweep folders, not both", r.stderr)

    def test_experiment_report(self):
        """analyze-experiment on the example data set, against the fixture run: pulses and Fig. 23."""
        data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "examples", "experiment",
                            "example_75pct_30fill.csv")
        out = os.path.join(self.tmp, "experiment")
        r = millsense("analyze-experiment", data, "--dem", self.run_dir, "--out", out)
        self.assertEqual(r.returncode, 0, f"analyze-experiment failed:\n{r.stdout}\n{r.stderr}")
        r = self.report(out)
        self.assertIn("experiment report: 2 figures, 0 skipped, 0 failed", r.stdout)
        index = self.assert_figures(out, ["exp_pulses", "exp_dem_overlay"])
        with open(os.path.join(out, "experiment.json")) as f:
            info = json.load(f)
        self.assertIn(f"{info['p_exp_w']:.4g}", index)
        self.assertIn(f"{info['diff_exp_dem_pct']:.2f}", index)
        # Without the DEM run the overlay is skipped with its reason, the rest is drawn.
        os.remove(os.path.join(out, "overlay_dem.csv"))
        r = self.report(out)
        self.assertIn("1 figures, 1 skipped, 0 failed", r.stdout)
        # compare refuses it: it is neither a run nor a sweep
        r = millsense("compare", out, self.run_dir, "--out", os.path.join(self.tmp, "exp_cmp"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("neither a run folder", r.stderr)

    def test_batch_means(self):
        """The standard error of a time mean against closed forms: white noise (sigma / sqrt(N)), the same
        with a lifter-periodic wave added (whole lifter periods per block: unchanged), and an AR(1) process
        (sigma_x sqrt((1 + phi) / ((1 - phi) N))). Tolerance 25 %: with 5 seeds the estimate, the largest of
        four block lengths, fell at 0.98-1.17 of the closed form."""
        sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src", "report"))
        import numpy as np
        import report_stats as rc

        rng = np.random.default_rng(7)
        rate, rev, n_lifters = 1000.0, 2.0, 30
        n = int(rate * rev * 4)
        t = (np.arange(n) + 0.5) / rate
        x = rng.normal(0.0, 1.0, n)
        white = rc.mean_stderr(t, x, rev, n_lifters)
        self.assertAlmostEqual(white * n ** 0.5, 1.0, delta=0.25)
        wave = x + 10.0 * np.sin(2 * np.pi * n_lifters * t / rev)
        self.assertAlmostEqual(rc.mean_stderr(t, wave, rev, n_lifters) / white, 1.0, delta=0.01)
        phi, e = 0.99, rng.normal(0.0, 1.0, n)
        y = np.empty(n)
        y[0] = e[0] / (1 - phi ** 2) ** 0.5
        for i in range(1, n):
            y[i] = phi * y[i - 1] + e[i]
        closed = (1 - phi ** 2) ** -0.5 * ((1 + phi) / ((1 - phi) * n)) ** 0.5
        self.assertAlmostEqual(rc.mean_stderr(t, y, rev, n_lifters) / closed, 1.0, delta=0.25)
        # Two signals that trade a slow common total (a = slow + noise, b = -slow + noise, noise sd 5): the
        # block means (30 blocks of 266 samples, 4 lifter periods ~ 1/8 revolution) are anti-correlated by
        # -var(slow) / (var(slow) + 25 / 266) = -0.91 (sampling sd ~0.03 with 30 blocks: 0.1), while the
        # samples hardly are (-1 / 26). Independent signals: 0 (sd 1 / sqrt(29) = 0.19: 0.6).
        length = int(rc.block_length_s(1 / 8, rev, n_lifters) * rate)
        self.assertEqual(length, 266)
        slow = np.repeat(rng.normal(0.0, 1.0, n // length + 1), length)[:n]
        a, b = slow + rng.normal(0.0, 5.0, n), -slow + rng.normal(0.0, 5.0, n)
        corr = rc.block_correlation(t, a, b, rev, n_lifters)
        self.assertAlmostEqual(corr, -1.0 / (1.0 + 25.0 / 266), delta=0.1)
        self.assertLess(abs(np.corrcoef(a, b)[0, 1]), 0.1)
        self.assertLess(abs(rc.block_correlation(t, x, rng.normal(0.0, 1.0, n), rev, n_lifters)), 0.6)
        self.assertTrue(np.isnan(rc.block_correlation(t, x, np.ones(n), rev, n_lifters)))
        # Lag 1 of the block means: white noise 0 (bias -1/30, sd 0.18: 0.55); the rate of change of a
        # random level, d = diff(level), -1/2 (a block's rise is the next one's fall: blocks of one level
        # each, the block means e_k - e_{k-1}; sd ~0.15 with 30 blocks: 0.3).
        self.assertLess(abs(rc.block_lag1_autocorrelation(t, x, rev, n_lifters)), 0.55)
        level = np.repeat(rng.normal(0.0, 1.0, n // length + 2), length)[:n + 1]
        self.assertAlmostEqual(rc.block_lag1_autocorrelation(t, np.diff(level) * length, rev, n_lifters), -0.5,
                               delta=0.3)
        # Too short for 5 blocks of 1/16 revolution: no estimate rather than a wrong one.
        self.assertTrue(np.isnan(rc.mean_stderr(t[:200], x[:200], rev, n_lifters)))
        self.assertTrue(np.isnan(rc.block_correlation(t[:200], x[:200], x[:200], rev, n_lifters)))
        # The findings' slope error: two points give (y2 - y1) / (x2 - x1) +- hypot(se1, se2) / (x2 - x1);
        # three equally spaced ones weigh the middle point zero: hypot(se1, se3) / (x3 - x1).
        import report_findings as rf

        b, e = rf.slope_with_error(np.array([70.0, 80.0]), np.array([1.0, 3.0]), np.array([0.3, 0.4]), 70.0)
        self.assertAlmostEqual(b, 0.2, places=12)
        self.assertAlmostEqual(e, 0.5 / 10.0, places=12)
        b, e = rf.slope_with_error(np.array([70.0, 80.0, 90.0]), np.array([1.0, 2.0, 3.0]),
                                   np.array([0.3, 9.0, 0.4]), 70.0)
        self.assertAlmostEqual(e, 0.5 / 20.0, places=12)
        self.assertTrue(np.isnan(rf.slope_with_error(np.array([70.0, 80.0]), np.array([1.0, 3.0]),
                                                     np.array([0.3, np.nan]), 70.0)[1]))
        # fig_power_by_face (a): y / y_max with independent errors, relative errors in quadrature,
        # 0 at the reference point itself (its ratio is 1 exactly) and where an error is unknown.
        import report_sweep as rs

        # error_check: the chi^2 / dof range against the exact quantiles (scipy: 0.1211, 2.7858 at 4
        # dof); a quartic through an exact quartic leaves chi^2 = 0; Gaussian scatter of the stated size
        # gives chi^2 / dof = 1 (sd sqrt(2 / 395) = 0.07 at 400 points: 0.25 is 3.5 sd).
        lo, hi = rf.chi2_range(4)
        self.assertAlmostEqual(lo, 0.1211, delta=0.01)
        self.assertAlmostEqual(hi, 2.7858, delta=0.01)
        xs = np.linspace(55.0, 95.0, 9)
        quartic = 1e-4 * (xs - 50.0) ** 4 - 0.3 * xs ** 2 + 40 * xs
        chi2, dof = rf.smooth_fit_chi2(xs, quartic, np.full(9, 0.5))
        self.assertEqual(dof, 4)
        self.assertLess(chi2, 1e-12)
        xs = np.linspace(55.0, 95.0, 400)
        se = np.full(400, 2.0)
        chi2, dof = rf.smooth_fit_chi2(xs, 40 * xs + rng.normal(0.0, 2.0, 400), se)
        self.assertAlmostEqual(chi2 / dof, 1.0, delta=0.25)
        self.assertTrue(np.isnan(rf.smooth_fit_chi2(xs[:9], xs[:9], np.r_[np.full(8, 1.0), np.nan])[0]))
        se = rs.ratio_se([100.0, 200.0, 150.0], [3.0, 4.0, np.nan], 1)
        self.assertAlmostEqual(se[0], 0.5 * (0.03 ** 2 + 0.02 ** 2) ** 0.5, places=12)
        self.assertEqual(se[1], 0.0)
        self.assertEqual(se[2], 0.0)

    def test_real_run(self):
        """A copy of a simulated run (MILLSENSE_REPORT_REAL_RUN, e.g. the end-to-end quick run)."""
        src = os.environ.get("MILLSENSE_REPORT_REAL_RUN")
        if not src or not os.path.isfile(os.path.join(src, "analysis", "analysis.json")):
            self.skipTest("MILLSENSE_REPORT_REAL_RUN is not an analysed run folder")
        run = os.path.join(self.tmp, "real_run")
        shutil.copytree(src, run, ignore=shutil.ignore_patterns("report"))
        self.report(run)
        self.assert_figures(run, RUN_FIGURES)
        with open(os.path.join(run, "analysis", "analysis.json")) as f:
            t_ff = json.load(f)["t_ff_nm"]
        with open(os.path.join(run, "report", "index.html"), encoding="utf-8") as f:
            self.assertIn(f"{t_ff:.4g}", f.read())
        # compare reads the real files too: a run against its copy changes nothing.
        twin = os.path.join(self.tmp, "real_run_twin")
        shutil.copytree(run, twin)
        out = os.path.join(self.tmp, "real_compare")
        r = millsense("compare", run, twin, "--out", out)
        self.assertEqual(r.returncode, 0, f"compare failed:\n{r.stdout}\n{r.stderr}")
        self.assertIn("3 figures, 0 skipped, 0 failed", r.stdout)
        with open(os.path.join(out, "compare.json")) as f:
            cmp = json.load(f)
        self.assertEqual(cmp["case_differences"], {})
        self.assertGreater(cmp["runs"][0]["p_dem_ring_stderr_w"], 0)
        ch = cmp["changes_vs_baseline"][0]
        self.assertEqual(ch["p_dem_ring_w"]["change"], 0.0)
        self.assertFalse(ch["p_dem_ring_w"]["significant"])


    def test_wear_table(self):
        """scripts/wear_table.py: one row per step, lifter 0 from the wear steps' measurements (step 0
        from the first step's 'before'), depths from the step that made the mesh, powers from each run."""
        out = os.path.join(self.tmp, "wear-evo")

        def put(rel, obj):
            os.makedirs(os.path.dirname(os.path.join(out, rel)), exist_ok=True)
            with open(os.path.join(out, rel), "w") as f:
                json.dump(obj, f)
        put("step0/summary.json", {"p_dem_mill_w": 100.0, "p_dem_ring_w": 90.0})
        put("step0/analysis/analysis.json", {"t_ff_nm": 50.0, "toe_deg": 227.0})
        lifter = lambda h: {"height_m": h, "top_width_m": 0.1, "front_face_angle_deg": 30.0,
                            "back_face_angle_deg": 15.0}
        put("wear_1/wear_step.json", {"lifter0_before": lifter(0.065), "lifter0_after": lifter(0.056),
                                      "faces": {"TF": {"mean_depth_mm": 12.0}, "FF": {"mean_depth_mm": 10.0}}})
        put("step1/summary.json", {"p_dem_mill_w": 95.0})  # not analysed yet: its torques are nan
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "wear_table.py")
        r = subprocess.run([sys.executable, script, out, "4000"], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "profile_evolution.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual([row["step"] for row in rows], ["0", "1"])
        self.assertEqual(float(rows[1]["hours"]), 4000.0)
        self.assertEqual(float(rows[0]["lifter0_height_m"]), 0.065)
        self.assertEqual(float(rows[1]["lifter0_height_m"]), 0.056)
        self.assertEqual(float(rows[1]["TF_depth_mm"]), 12.0)
        self.assertEqual(float(rows[0]["TF_depth_mm"]), 0.0)
        self.assertEqual(rows[1]["BF_depth_mm"], "nan")
        self.assertEqual(float(rows[1]["p_dem_mill_w"]), 95.0)
        self.assertEqual(rows[1]["t_ff_nm"], "nan")
        self.assertEqual(float(rows[0]["t_ff_nm"]), 50.0)

    def test_restore_cases(self):
        """scripts/restore-cases.py: a study's committed per-condition folders become finished sweep
        cases (what sweep-merge reads, a DONE marker), a case already in the sweep folder is left alone,
        and a run that did not complete is refused."""
        results, sweep = os.path.join(self.tmp, "results"), os.path.join(self.tmp, "sweep")

        def put(rel, obj):
            os.makedirs(os.path.dirname(os.path.join(results, rel)), exist_ok=True)
            with open(os.path.join(results, rel), "w") as f:
                json.dump(obj, f)
        build = {"commit": "abc123", "version": "0.1.0"}
        for name in ("c65-j25", "c75-j32"):
            put(f"{name}/summary.json", {"status": "completed", "p_dem_mill_w": 1.0, "millsense": build})
            put(f"{name}/analysis.json", {"p_forces_w": 1.0})
        with open(os.path.join(results, "c65-j25", "average_forces.csv"), "w") as f:
            f.write("theta_deg,FN_FF\n0,1\n")  # kept by the study: the report's average-force figures
        os.makedirs(os.path.join(sweep, "cases", "c75-j32"))  # a newer run of its own
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "restore-cases.py")
        r = subprocess.run([sys.executable, script, results, sweep], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        case = os.path.join(sweep, "cases", "c65-j25")
        for rel in ("summary.json", "analysis/analysis.json", "analysis/average_forces.csv", "DONE"):
            self.assertTrue(os.path.isfile(os.path.join(case, rel)), rel)
        with open(os.path.join(case, "DONE")) as f:
            self.assertEqual(json.load(f)["millsense"], build)
        self.assertEqual(os.listdir(os.path.join(sweep, "cases", "c75-j32")), [])
        self.assertIn("left alone", r.stdout)
        put("c85-j25/summary.json", {"status": "running"})
        put("c85-j25/analysis.json", {})
        r = subprocess.run([sys.executable, script, results, sweep], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("c85-j25", r.stderr)

    def test_collect_cases(self):
        """scripts/collect-cases.py: a sweep's own finished cases are copied to one folder each (what
        restore-cases.py reads back), restored and unfinished ones are not, a second pass finds them
        collected, and a condition run again is not overwritten without --replace."""
        sweep, results = os.path.join(self.tmp, "collect-sweep"), os.path.join(self.tmp, "collected")

        def put(rel, text):
            os.makedirs(os.path.dirname(os.path.join(sweep, "cases", rel)), exist_ok=True)
            with open(os.path.join(sweep, "cases", rel), "w") as f:
                f.write(text)
        for name, done in (("c65-j25", "{}"), ("c75-j25", '{"restored_from": "docs/x"}'), ("c85-j32", None)):
            put(f"{name}/summary.json", json.dumps({"status": "completed" if done else "running"}))
            put(f"{name}/analysis/analysis.json", "{}")
            if done:
                put(f"{name}/DONE", done)
        put("c65-j25/analysis/average_forces.csv", "theta_deg,FN_FF\n0,1\n")
        put("c65-j25/log.txt", "log\n")
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "collect-cases.py")
        run = lambda *a: subprocess.run([sys.executable, script, sweep, results, *a], capture_output=True, text=True)
        r = run()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(sorted(os.listdir(results)), ["c65-j25"])
        self.assertEqual(sorted(os.listdir(os.path.join(results, "c65-j25"))),
                         ["analysis.json", "average_forces.csv", "log.txt", "summary.json"])
        self.assertIn("already collected: c65-j25", run().stdout)
        put("c65-j25/summary.json", json.dumps({"status": "completed", "p_dem_mill_w": 2.0}))  # run again
        r = run()
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("--replace", r.stderr)
        self.assertEqual(run("--replace").returncode, 0)
        with open(os.path.join(results, "c65-j25", "summary.json")) as f:
            self.assertEqual(json.load(f)["p_dem_mill_w"], 2.0)

    def test_collect_cases_front_views(self):
        """collect-cases.py keeps a lean copy of the last particle snapshot for the conditions Fig. 26 shows
        (the planned fill nearest 35 %, the paper's four speeds), not for the others; the copy holds the
        snapshot to its rounding (0.05 mm, 0.5 mm/s) and the ring's section at the snapshot's drum angle;
        and a study restored from the collected folders, without any run's vtk/, draws its four front
        views with their lifters."""
        import numpy as np
        src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "src", "report")
        if src not in sys.path:
            sys.path.insert(0, src)
        import report_frontview as fv
        sweep, results = os.path.join(self.tmp, "fv-sweep"), os.path.join(self.tmp, "fv-collected")
        speeds, fills = [0.65, 0.75, 0.85, 0.95], [0.25, 0.35]
        self.make_sweep(sweep, speeds, fills)
        planned = []
        for fill in fills:
            for speed in speeds:
                name = f"s{round(100 * speed)}_f{round(100 * fill)}"
                case = os.path.join(sweep, "cases", name)
                shutil.copy(os.path.join(self.run_dir, "signals.csv"), case)  # the drum angle of the snapshot
                with open(os.path.join(case, "summary.json")) as f:
                    summary = json.load(f)
                summary["status"] = "completed"
                with open(os.path.join(case, "summary.json"), "w") as f:
                    json.dump(summary, f)
                planned.append({"name": name, "speed_frac": speed, "fill_frac": fill, "index": len(planned)})
        with open(os.path.join(sweep, "sweep.json"), "w") as f:
            json.dump({"cases": planned}, f)
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "collect-cases.py")
        r = subprocess.run([sys.executable, script, sweep, results], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        for c in planned:
            kept = os.path.isfile(os.path.join(results, c["name"], fv.LEAN_PARTICLES_FILE))
            self.assertEqual(kept, c["fill_frac"] == 0.35, c["name"])
        run, lean = os.path.join(sweep, "cases", "s75_f35"), os.path.join(results, "s75_f35")
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
        xyz, radius, speed, section, why = fv.final_snapshot(run, summary)
        self.assertEqual(why, "")
        lxyz, lradius, lspeed, lsection, lwhy = fv.final_snapshot(lean, summary)
        self.assertEqual(lwhy, "")
        self.assertEqual(lxyz.shape, xyz.shape)
        self.assertLessEqual(np.abs(lxyz - xyz).max(), 0.5e-4 + 1e-9)  # 4 decimals of a metre
        self.assertLessEqual(np.abs(lradius - radius).max(), 0.5e-6 + 1e-12)
        self.assertLessEqual(np.abs(lspeed - speed).max(), 0.5e-3 + 1e-9)
        self.assertEqual(lsection.shape, section.shape)
        self.assertLessEqual(np.abs(lsection - section).max(), 0.5e-5 + 1e-9)
        self.assertLess(os.path.getsize(os.path.join(lean, fv.LEAN_PARTICLES_FILE)),
                        0.5 * os.path.getsize(os.path.join(run, fv.PARTICLES_FILE)))
        # a second pass changes nothing (the gzip header carries no time)
        before = open(os.path.join(lean, fv.LEAN_PARTICLES_FILE), "rb").read()
        os.remove(os.path.join(lean, fv.LEAN_PARTICLES_FILE))
        r = subprocess.run([sys.executable, script, sweep, results], capture_output=True, text=True)
        self.assertIn("s75_f35: added front_particles.csv.gz", r.stdout)
        self.assertEqual(open(os.path.join(lean, fv.LEAN_PARTICLES_FILE), "rb").read(), before)
        # the study restored on a machine without the runs: every front view drawn, lifters included
        restored = os.path.join(self.tmp, "fv-restored")
        os.makedirs(restored)
        shutil.copy(os.path.join(sweep, "summary.csv"), restored)
        restore = os.path.join(os.path.dirname(script), "restore-cases.py")
        r = subprocess.run([sys.executable, restore, results, restored], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(restored, "cases", "s75_f35", "vtk")))
        fig = self.figures(restored, sweep=True, names=["fig26_front_views"])["fig26_front_views"]
        panels = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
        self.assertEqual([ax.get_title() for ax in panels], [f"{round(100 * v)} % speed" for v in speeds])
        for ax in panels:
            self.assertEqual(len(ax.collections[0].get_offsets()), len(xyz))  # the particles
            self.assertEqual(len(ax.collections[1].get_segments()), len(section))  # the lifters
            self.assertFalse([t for t in ax.texts if "not drawn" in t.get_text()])

    def test_wear_evolution_outlives_its_machine(self):
        """scripts/wear-evolution.sh with WEAR_KEEP: each finished step and worn case is copied to the keep
        folder, and a chain started again in an empty folder takes them from there: it simulates only the
        steps the keep folder lacks (a stand-in millsense logs what it is asked to do)."""
        fake = os.path.join(self.tmp, "fake-millsense")
        log = os.path.join(self.tmp, "calls.log")
        with open(fake, "w") as f:
            f.write(f"""#!/usr/bin/env bash
set -e
echo "$*" >> {log}
case $1 in
  simulate) out=$4; mkdir -p "$out"; echo '{{"status": "completed", "p_dem_mill_w": 100}}' > "$out/summary.json"
            echo log > "$out/log.txt"; echo wear > "$out/wear_triangles.csv" ;;
  analyze) mkdir -p "$2/analysis"; echo '{{"t_ff_nm": 1}}' > "$2/analysis/analysis.json"
           echo theta_deg > "$2/analysis/average_forces.csv" ;;
  wear-step) out=$6; mkdir -p "$out/geometry"; echo solid > "$out/geometry/FF.stl"
             echo '# worn' > "$out/case.toml"; echo '{{"faces": {{}}}}' > "$out/wear_step.json" ;;
  compare) ;;
esac
""")
        os.chmod(fake, 0o755)
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                              "wear-evolution.sh")
        keep = os.path.join(self.tmp, "kept")
        env = dict(os.environ, MILLSENSE=fake, WEAR_KEEP=keep)

        def chain(out, steps):
            open(log, "w").close()
            r = subprocess.run(["bash", script, "case.toml", str(steps), "4000", out], env=env,
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(log) as f:
                return [line.split()[0] for line in f]
        self.assertEqual(chain(os.path.join(self.tmp, "first"), 1),
                         ["simulate", "analyze", "wear-step", "simulate", "analyze", "wear-step", "compare"])
        for rel in ("step0/summary.json", "step0/analysis/analysis.json", "step0/analysis/average_forces.csv",
                    "step1/log.txt", "wear_1/case.toml", "wear_1/geometry/FF.stl", "wear_1/wear_step.json",
                    "wear_2/case.toml"):
            self.assertTrue(os.path.isfile(os.path.join(keep, rel)), rel)
        # a new machine: nothing but the keep folder; two steps more than were kept
        again = os.path.join(self.tmp, "second")
        self.assertEqual(chain(again, 3),
                         ["simulate", "analyze", "wear-step", "simulate", "analyze", "wear-step", "compare"])
        self.assertTrue(os.path.isfile(os.path.join(again, "step1", "summary.json")))
        self.assertTrue(os.path.isfile(os.path.join(keep, "wear_4", "case.toml")))
        with open(log) as f:  # step 2 runs the worn case that the first chain left
            self.assertIn(os.path.join(again, "wear_2", "case.toml"), f.readlines()[0])


def main():
    global MILLSENSE
    ap = argparse.ArgumentParser()
    ap.add_argument("--millsense", required=True)
    ap.add_argument("tests", nargs="*")
    args = ap.parse_args()
    MILLSENSE = os.path.abspath(args.millsense)
    os.environ["MILLSENSE"] = MILLSENSE  # report_schema asks it for the file names when imported directly
    loader = unittest.TestLoader()
    suite = loader.loadTestsFromNames(args.tests, sys.modules[__name__]) if args.tests \
        else loader.loadTestsFromTestCase(ReportTest)
    result = unittest.TextTestRunner(verbosity=2).run(suite)
    if not result.wasSuccessful():
        return 1
    ran_only_skips = result.testsRun > 0 and len(result.skipped) == result.testsRun
    return 77 if ran_only_skips else 0


if __name__ == "__main__":
    sys.exit(main())
