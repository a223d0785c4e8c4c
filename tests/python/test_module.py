# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""The Python module against the command line it wraps: same numbers, same errors (docs/python.md).

Run by ctest with PYTHONPATH set to the build's python/ folder and CORDEM_BIN naming the executable."""
import csv
import json
import math
import os
import pathlib
import subprocess
import tempfile
import unittest

import numpy as np

import cordem

CORDEM = os.environ["CORDEM_BIN"]
SOURCE = pathlib.Path(os.environ["CORDEM_SOURCE_DIR"])
# The measured values in the commands' JSON: seconds of wall clock and of CPU.
TIMINGS = {"wall_s", "cpu_s"}


def run_cli(*args):
    return subprocess.run([CORDEM, *map(str, args)], capture_output=True, text=True, check=False)


def cli_json(*args):
    r = run_cli(*args)
    if r.returncode != 0:
        raise AssertionError(f"cordem {' '.join(map(str, args))}: exit {r.returncode}: {r.stderr}")
    return json.loads(r.stdout)


def assert_same(test, got, expected, path="", ignore=TIMINGS):
    """Every value equal, numbers bit for bit (JSON text round-trips doubles); returns how many numbers compared."""
    if isinstance(expected, dict):
        test.assertIsInstance(got, dict, path)
        test.assertEqual(sorted(got), sorted(expected), path)
        return sum(assert_same(test, got[k], v, f"{path}.{k}", ignore) for k, v in expected.items() if k not in ignore)
    if isinstance(expected, list):
        test.assertIsInstance(got, list, path)
        test.assertEqual(len(got), len(expected), path)
        return sum(assert_same(test, g, e, f"{path}[{i}]", ignore) for i, (g, e) in enumerate(zip(got, expected)))
    test.assertEqual(type(got), type(expected), path)
    test.assertEqual(got, expected, path)
    return 1 if isinstance(expected, (int, float)) and not isinstance(expected, bool) else 0


def first_line_of_error(*args):
    r = run_cli(*args)
    assert r.returncode == 2, (args, r.returncode, r.stderr)
    return r.stderr.splitlines()[0]


class Scratch(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="cordem_python_")
        self.dir = pathlib.Path(self._tmp.name)

    def tearDown(self):
        self._tmp.cleanup()


class Collide(Scratch):
    def test_returns_the_numbers_of_the_command_lines_json(self):
        r = cordem.collide(angle=60, velocity=0.9, cor=0.45)
        expected = cli_json("collide", "--angle", 60, "--velocity", 0.9, "--cor", 0.45, "--json")
        numbers = assert_same(self, r, expected)
        self.assertGreater(numbers, 50)
        self.assertGreaterEqual(r["run"]["wall_s"], 0.0)
        self.assertEqual(r["input"]["cor"], 0.45)

    def test_flags_with_values_lists_and_switches(self):
        kwargs = dict(angle=45, velocity=1.2, cor=0.5, repeats=2, seed=7, post_window=1.5e-3, no_fast_forward=True)
        r = cordem.collide(**kwargs)
        expected = cli_json("collide", "--angle", 45, "--velocity", 1.2, "--cor", 0.5, "--repeats", 2, "--seed", 7,
                            "--post-window", "0.0015", "--no-fast-forward", "--json")
        assert_same(self, r, expected)
        self.assertEqual(r["input"]["repeats"], 2)
        self.assertEqual(sorted(r["cor"]["energetic"]), ["mean", "sd", "valid"])
        # Fast-forward replayed step by step changes no result, only the number of steps (docs/scene-format.md);
        # the default exact free flight agrees to round-off.
        replayed = cordem.collide(**{**kwargs, "no_fast_forward": False, "per_step_flight": True})
        assert_same(self, replayed["cor"], r["cor"])
        assert_same(self, replayed["post"], r["post"])
        exact = cordem.collide(**{**kwargs, "no_fast_forward": False})
        for key in ("mean", "sd"):
            self.assertAlmostEqual(exact["cor"]["energetic"][key], r["cor"]["energetic"][key], delta=1e-12)

    def test_bad_input_raises_the_command_lines_message(self):
        cases = [
            (dict(angle=100, velocity=0.9, cor=0.45), ["--angle", 100, "--velocity", 0.9, "--cor", 0.45]),
            (dict(angle=60, velocity=-1, cor=0.45), ["--angle", 60, "--velocity=-1", "--cor", 0.45]),
            (dict(angle=60, velocity=0.9, cor=1.5), ["--angle", 60, "--velocity", 0.9, "--cor", 1.5]),
            (dict(angle=60, velocity=0.9, mode="sideways"), ["--angle", 60, "--velocity", 0.9, "--mode", "sideways"]),
            (dict(angle=60), ["--angle", 60]),  # CLI11's own check: --velocity is required
            (dict(angle="steep", velocity=0.9), ["--angle", "steep", "--velocity", 0.9]),
        ]
        for kwargs, args in cases:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as caught:
                    cordem.collide(**kwargs)
                self.assertEqual(str(caught.exception), first_line_of_error("collide", *args))

    def test_a_keyword_the_command_does_not_have_is_a_type_error(self):
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'velcity'"):
            cordem.collide(angle=60, velcity=0.9)
        with self.assertRaisesRegex(TypeError, "'json'"):
            cordem.collide(angle=60, velocity=0.9, json=True)
        with self.assertRaisesRegex(TypeError, "is a flag"):
            cordem.collide(angle=60, velocity=0.9, no_fast_forward=1)


class Grain(Scratch):
    def test_default_and_generated_grains_match_the_command_line(self):
        r = cordem.grain()
        assert_same(self, r, cli_json("grain", "--json"))
        self.assertEqual(r["mass_kg"], r["volume_m3"] * r["density_kg_m3"])
        r = cordem.grain(H=11, spheres=20, density=1200, out=self.dir / "g")
        assert_same(self, r, cli_json("grain", "--H", 11, "--spheres", 20, "--density", 1200, "--out", self.dir / "g",
                                      "--json"))
        self.assertEqual(r["dims_mm"]["H"], 11)
        self.assertTrue((self.dir / "g" / "template.csv").is_file())

    def test_all_problems_and_excluded_flags_as_the_command_line_reports_them(self):
        for kwargs, args in [(dict(spheres=2, rmin=-1), ["--spheres", 2, "--rmin=-1"]),
                             (dict(template="t.csv", H=10), ["--template", "t.csv", "--H", 10]),
                             (dict(density=0), ["--density", 0])]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as caught:
                    cordem.grain(**kwargs)
                self.assertEqual(str(caught.exception), first_line_of_error("grain", *args))


class Analyze(Scratch):
    def test_a_collide_export_as_the_command_line_analyses_it(self):
        out = self.dir / "collision"
        cordem.collide(angle=60, velocity=0.9, cor=0.45, out=out)
        r = cordem.analyze(out)
        assert_same(self, r, cli_json("analyze", out, "--json"))
        self.assertEqual(len(r["collisions"]), 1)
        second = self.dir / "second"
        cordem.collide(angle=45, velocity=1.2, cor=0.5, out=second)
        assert_same(self, cordem.analyze(out, second), cli_json("analyze", out, second, "--json"))
        assert_same(self, cordem.analyze(paths=[out], format="cordem", episode_gap=1e-3),
                    cli_json("analyze", out, "--format", "cordem", "--episode-gap", "0.001", "--json"))
        with self.assertRaises(ValueError) as caught:
            cordem.analyze(out, format="yade")
        self.assertEqual(str(caught.exception), first_line_of_error("analyze", out, "--format", "yade"))
        with self.assertRaises(ValueError) as caught:
            cordem.analyze(self.dir / "missing")
        self.assertEqual(str(caught.exception), first_line_of_error("analyze", self.dir / "missing"))


class Simulate(Scratch):
    SCENE = SOURCE / "examples" / "two_clumps.toml"

    def test_summary_and_time_series(self):
        settings = ["simulation.duration=2e-3"]
        r = cordem.simulate(self.SCENE, out=self.dir / "py", set=settings, quiet=True)
        cli = run_cli("simulate", self.SCENE, "--out", self.dir / "cli", "--set", settings[0], "--quiet")
        self.assertEqual(cli.returncode, 0, cli.stderr)
        assert_same(self, r["summary"], json.loads((self.dir / "py" / "summary.json").read_text()))
        # Same inputs, same state bit for bit (state_hash), whichever front end ran it.
        assert_same(self, r["summary"], json.loads((self.dir / "cli" / "summary.json").read_text()))

        bodies = r["bodies"]
        with open(self.dir / "cli" / "bodies.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertGreater(len(rows), 2)
        self.assertEqual(sorted(bodies), sorted(rows[0]))
        for name, column in bodies.items():
            self.assertIsInstance(column, np.ndarray)
            self.assertEqual(column.dtype, np.float64)
            np.testing.assert_array_equal(column, [float(row[name]) for row in rows], err_msg=name)
        # The columns are what they say: translational kinetic energy is m v^2 / 2 of each body's mass.
        with open(self.dir / "py" / "body_properties.csv", newline="") as f:
            mass = {float(row["id"]): float(row["mass"]) for row in csv.DictReader(f)}
        m = np.array([mass[i] for i in bodies["id"]])
        speed2 = bodies["vx"] ** 2 + bodies["vy"] ** 2 + bodies["vz"] ** 2
        np.testing.assert_allclose(bodies["ke_trans"], 0.5 * m * speed2, rtol=1e-12, atol=1e-300)
        self.assertTrue(r["contacts"] is None or isinstance(r["contacts"]["t"], np.ndarray))

    def test_bad_override_as_the_command_line_reports_it(self):
        with self.assertRaises(ValueError) as caught:
            cordem.simulate(self.SCENE, out=self.dir / "x", set=["simulation.duration=-1"])
        self.assertEqual(str(caught.exception),
                         first_line_of_error("simulate", self.SCENE, "--out", self.dir / "x", "--set",
                                             "simulation.duration=-1"))
        self.assertFalse((self.dir / "x").exists())
        with self.assertRaises(ValueError) as caught:
            cordem.simulate(self.SCENE)
        self.assertEqual(str(caught.exception), first_line_of_error("simulate", self.SCENE))


class Calibrate(Scratch):
    def test_returns_the_summary_it_writes(self):
        conditions = self.dir / "conditions.csv"
        conditions.write_text("impact_angle_deg,impact_velocity_m_s,kinematic_cor_mean,kinematic_cor_stdev\n"
                              "60,0.9,0.438,0.039\n30,1.2,0.52,0.05\n")
        # F(e) = fixed + slope (e - fixed) with fixed = 1.1 e_K: the COR that reproduces itself is 1.1 e_K.
        kwargs = dict(model="synthetic-affine:ratio=1.1", conditions=conditions, method="robust", repeats=2,
                      jobs=2, progress="none", tolerance=1e-6, max_evaluations=60)
        r = cordem.calibrate(out=self.dir / "py", **kwargs)
        assert_same(self, r, json.loads((self.dir / "py" / "summary.json").read_text()))
        self.assertEqual([(c["impact_angle_deg"], c["kinematic_cor_mean"]) for c in r["conditions"]],
                         [(60, 0.438), (30, 0.52)])
        for c in r["conditions"]:
            self.assertTrue(math.isclose(c["calibrated_cor"], 1.1 * c["kinematic_cor_mean"], abs_tol=1e-5), c)
        cli = run_cli("calibrate", "--out", self.dir / "cli", *[f"--{k.replace('_', '-')}={v}" for k, v in kwargs.items()])
        self.assertEqual(cli.returncode, 0, cli.stderr)
        assert_same(self, r, json.loads((self.dir / "cli" / "summary.json").read_text()))

    def test_checks_of_the_command_line(self):
        for kwargs, args in [(dict(repeats=0), ["--repeats", 0]), (dict(method="newton"), ["--method", "newton"])]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as caught:
                    cordem.calibrate(model="synthetic-identity", out=self.dir / "x", **kwargs)
                self.assertEqual(str(caught.exception),
                                 first_line_of_error("calibrate", "--model", "synthetic-identity", "--out",
                                                     self.dir / "x", *args))
        self.assertIn("synthetic-affine", cordem.calibrate(list_models=True))


if __name__ == "__main__":
    unittest.main()
