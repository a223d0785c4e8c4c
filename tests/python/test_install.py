# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""`cmake --install` into a fresh prefix: the binary, the Python module (imported from there with PYTHONPATH set),
the data and the documents (README.md, "Install")."""
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import unittest

BUILD = pathlib.Path(os.environ["CORDEM_BUILD_DIR"])
SOURCE = pathlib.Path(os.environ["CORDEM_SOURCE_DIR"])
PYTHON_DIR = os.environ["CORDEM_PYTHON_INSTALL_DIR"]


class Install(unittest.TestCase):
    def test_installed_tree_runs_without_the_build(self):
        with tempfile.TemporaryDirectory(prefix="cordem_install_") as tmp:
            prefix = pathlib.Path(tmp)
            r = subprocess.run([os.environ["CORDEM_CMAKE"], "--install", BUILD, "--prefix", prefix], capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)

            binary = prefix / "bin" / "cordem"
            collide = subprocess.run([binary, "collide", "--angle", "60", "--velocity", "0.9", "--cor", "0.45", "--json"],
                                     capture_output=True, text=True)
            self.assertEqual(collide.returncode, 0, collide.stderr)

            env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            env["PYTHONPATH"] = str(prefix / PYTHON_DIR)
            script = ("import cordem, json, sys; r = cordem.collide(angle=60, velocity=0.9, cor=0.45); "
                      "print(json.dumps({'file': cordem.__file__, 'cor': r['cor']}))")
            py = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env,
                                cwd=prefix)
            self.assertEqual(py.returncode, 0, py.stderr)
            out = json.loads(py.stdout)
            self.assertTrue(pathlib.Path(out["file"]).resolve().is_relative_to(prefix.resolve()), out["file"])
            self.assertEqual(out["cor"], json.loads(collide.stdout)["cor"])

            share = prefix / "share"
            for relative in ["data/paper/parameters.toml", "data/paper/table1_kinematic_cor.csv",
                             "data/grain/wedge_maize_42.csv", "examples/two_clumps.toml"]:
                installed = share / "cordem" / relative
                self.assertEqual(installed.read_bytes(), (SOURCE / relative).read_bytes(), relative)
            docs = share / "doc" / "cordem"
            for name in ["README.md", "python.md", "calibration.md"]:
                self.assertTrue((docs / name).is_file(), name)


if __name__ == "__main__":
    unittest.main()
