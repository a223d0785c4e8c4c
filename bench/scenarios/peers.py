# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""Side-by-side scenario benchmarks: cordem, LIGGGHTS and Yade on the same scenes (bench/scenarios/README.md).

Writes the shared states and every code's input (scenes.py), runs each code --repeats times in turn,
and writes bench/results/<machine>/peers_<date>_{runs,summary,physics,memory}.csv. The physics of each collision
scene (COR, contact duration) comes from one extra run per code with output every step.
"""
import argparse
import csv
import datetime
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scenes  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# Timed steps per case, chosen so that a full run (3 repeats of every code) stays near 10 minutes on a
# 2-core machine; the collisions run long past separation, which is where a fast-forward pays.
STEPS = {"spheres": 200000, "clumps": 100000, "bulk10k": 500, "bulk50k": 200, "touch10k": 100,
         "touch20k": 200,  # the contact-bound bulk figure of docs/performance.md ("Bulk: Verlet list")
         "rig": 240000}  # rig, LIGGGHTS only (cordem's is `cordem collide`, 2.2e5 steps): its grains arrive ~10 ms later
PHYSICS_STEPS = {"spheres": 500, "clumps": 2000}
# Yade's bulk step costs about 10x LIGGGHTS'; it runs a quarter of the steps. The spheres fall 0.2 um in
# 200 steps, so the per-particle-step cost does not depend on how many steps are timed.
YADE_BULK_STEP_FACTOR = 0.25
# The paper's example condition (60 deg, 0.9 m/s) with the a and beta that `cordem collide` solved for it,
# so the timed rig run skips the search.
RIG = {"angle": 60.0, "velocity": 0.9, "a_mm": 59.80020769089679, "beta_deg": 49.67200943836984}


def machine_name():
    return re.sub(r"[^A-Za-z0-9_.-]", "_", platform.node())


def load1():
    return os.getloadavg()[0]


def timed(cmd, cwd=None, env=None):
    """Runs cmd under /usr/bin/time -v; returns (stdout+stderr, process seconds, peak RSS kB)."""
    full = (["/usr/bin/time", "-v"] if os.path.exists("/usr/bin/time") else []) + cmd
    start = time.perf_counter()
    p = subprocess.run(full, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - start
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stdout[-3000:]}")
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stdout)
    return p.stdout, wall, int(m.group(1)) if m else None


def task_clock_s(cmd, cwd=None, env=None):
    """CPU seconds of a whole process (perf stat task-clock; None without perf)."""
    if not shutil.which("perf"):
        return None
    p = subprocess.run(["perf", "stat", "-x,", "-e", "task-clock"] + cmd, cwd=cwd, env=env, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    m = re.search(r"^([0-9.]+),msec,task-clock", p.stderr, re.M)
    return float(m.group(1)) / 1000.0 if p.returncode == 0 and m else None


class Runner:
    def __init__(self, args):
        self.cordem = os.path.abspath(args.cordem)
        self.work = os.path.abspath(args.work)
        self.scale = args.scale
        self.codes = set(args.codes.split(","))
        self.baseline = os.path.abspath(args.baseline) if args.baseline else None
        self.exact_free_flight = False
        self.cpu = args.cpu
        self.cases = json.load(open(os.path.join(self.work, "cases.json")))
        self.ff_sets = None
        self.last_rig = None
        # Each code gets its thread count explicitly; nothing else (OpenMP defaults, BLAS) may spread.
        self.env = dict(os.environ, OMP_NUM_THREADS="1")
        if os.geteuid() == 0:  # Open MPI refuses root unless told
            self.env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")

    def steps(self, case):
        return max(10, int(STEPS[case] * self.scale))

    def detect_fast_forward(self, key):
        """The --set pair (off, on) if this cordem knows the fast-forward switch, else None."""
        scene = os.path.join(self.work, "cordem_spheres_physics.toml")
        out = os.path.join(self.work, "out", "probe")
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([self.cordem, "simulate", scene, "--out", out, "--quiet", "--set", f"{key}=false",
                            "--set", "output.bodies=false", "--set", "output.contacts=false"],
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.ff_sets = ([f"{key}=false"], [f"{key}=true"]) if p.returncode == 0 else None
        return self.ff_sets

    # One timed run per call; each returns run_s (the stepping only), steps, sim_s and rss_kb.

    def detect_exact_free_flight(self):
        """True if this cordem knows simulation.exact_free_flight (one exact step per fast-forward)."""
        scene = os.path.join(self.work, "cordem_spheres_physics.toml")
        out = os.path.join(self.work, "out", "probe")
        shutil.rmtree(out, ignore_errors=True)
        p = subprocess.run([self.cordem, "simulate", scene, "--out", out, "--quiet", "--set",
                            "simulation.exact_free_flight=true", "--set", "output.bodies=false", "--set",
                            "output.contacts=false"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return p.returncode == 0

    def run_cordem(self, case, threads, sets, binary=None):
        steps = self.steps(case)
        scene = os.path.join(self.work, f"cordem_{case}.toml")
        out = os.path.join(self.work, "out", f"cordem_{case}")
        shutil.rmtree(out, ignore_errors=True)
        cmd = [binary or self.cordem, "simulate", scene, "--out", out, "--quiet", "--set", f"simulation.threads={threads}"]
        for s in sets:
            cmd += ["--set", s]
        _, _, rss = timed(cmd, env=self.env)
        summary = json.load(open(os.path.join(out, "summary.json")))
        contacts = summary["contact_rows"] / summary["samples"] if summary.get("contact_rows") else None
        cpu = summary.get("cpu_s")
        if cpu is None and self.cpu:
            # An engine without cpu_s: the loop's CPU is the whole process's less a one-step run's (the set-up).
            full = task_clock_s(cmd, env=self.env)
            one = task_clock_s(cmd + ["--set", f"simulation.duration={self.cases[case]['time_step']!r}"], env=self.env)
            cpu = full - one if full is not None and one is not None else None
        return {"run_s": summary["wall_s"], "steps": summary["steps"], "sim_s": summary["end_time"], "rss_kb": rss,
                "contacts": contacts, "cpu_s": cpu}

    def run_liggghts(self, case, procs):
        steps = self.steps(case)
        cmd = ["liggghts", "-in", f"in.{case}", "-log", "none", "-echo", "none"]
        if procs > 1:
            cmd = ["mpirun", "-np", str(procs)] + cmd
        text, _, rss = timed(cmd, cwd=self.work, env=self.env)
        loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", text)
        if not loops:
            raise RuntimeError(f"LIGGGHTS printed no loop time:\n{text[-3000:]}")
        run_s, _, n = loops[-1]
        contacts = re.findall(r"^\s*\d+\s+\d+\s+([0-9.eE+-]+)\s*$", text, re.M)
        cpu = None
        if self.cpu and procs == 1:
            # The loop's CPU: the whole process's less that of the same input with a one-step second run (set-up).
            full = task_clock_s(cmd, cwd=self.work, env=self.env)
            one = task_clock_s(["liggghts", "-in", f"in.{case}_setup", "-log", "none", "-echo", "none"], cwd=self.work,
                               env=self.env) if os.path.exists(os.path.join(self.work, f"in.{case}_setup")) else None
            cpu = (full - one) * steps / int(n) if full is not None and one is not None else None
        # The timed run is the second `run`: steps - 1; scale to the full count for a per-step figure.
        return {"run_s": float(run_s) * steps / int(n), "steps": steps, "sim_s": steps * self.cases[case]["time_step"],
                "rss_kb": rss, "contacts": float(contacts[-1]) / 2 if contacts else None, "cpu_s": cpu}

    def run_yade(self, case, threads, physics=False):
        steps = PHYSICS_STEPS[case] if physics else self.steps(case)
        if scenes.is_bulk(case):
            steps = max(10, int(steps * YADE_BULK_STEP_FACTOR))
        cmd = ["yade", "-n", "-x", f"-j{threads}", os.path.join(HERE, "yade_scene.py"), self.work, case, str(steps)]
        if physics:
            cmd.append("physics")
        text, _, rss = timed(cmd, env=self.env)
        m = re.search(r"^RESULT (.*)$", text, re.M)
        if not m:
            raise RuntimeError(f"Yade printed no result:\n{text[-3000:]}")
        r = json.loads(m.group(1))
        r.update(rss_kb=rss, sim_s=steps * self.cases[case]["time_step"])
        return r

    def collide_has_fast_forward_switch(self):
        p = subprocess.run([self.cordem, "collide", "--help"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        return "--no-fast-forward" in p.stdout

    def run_rig(self, extra=()):
        cmd = rig_command(self.cordem) + ["--json", *extra]
        text, wall, rss = timed(cmd, env=self.env)
        j = json.loads(text[text.index("{"):text.rindex("}") + 1])
        self.last_rig = j
        run = j.get("run", {})
        # run_s: the simulation as collide times it; process_s: the whole command, what a user waits for.
        return {"run_s": run.get("wall_s", wall), "process_s": wall, "steps": run.get("steps"),
                "sim_s": run.get("simulated_s"), "rss_kb": rss}


def rig_command(cordem):
    return [cordem, "collide", "--angle", str(RIG["angle"]), "--velocity", str(RIG["velocity"]), "--mode", "rig",
            "--cor", str(scenes.RESTITUTION), "--a", repr(RIG["a_mm"]), "--beta", repr(RIG["beta_deg"])]


def variants(runner, case):
    """(code, variant, threads, callable) for every timed configuration of a case."""
    out = []
    if case in ("spheres", "clumps"):
        if runner.ff_sets:
            off, on = runner.ff_sets
            out.append(("cordem", "fast_forward_off", 1, lambda: runner.run_cordem(case, 1, off)))
            out.append(("cordem", "fast_forward_on", 1, lambda: runner.run_cordem(case, 1, on)))
            if runner.exact_free_flight:  # both forms named: a baseline build may have the other default
                out.append(("cordem", "per_step_flight", 1,
                            lambda: runner.run_cordem(case, 1, on + ["simulation.exact_free_flight=false"])))
                out.append(("cordem", "exact_free_flight", 1,
                            lambda: runner.run_cordem(case, 1, on + ["simulation.exact_free_flight=true"])))
        else:
            out.append(("cordem", "default", 1, lambda: runner.run_cordem(case, 1, [])))
        if runner.baseline:  # another cordem build, its default settings, in the same run
            out.append(("cordem", "baseline", 1, lambda: runner.run_cordem(case, 1, [], binary=runner.baseline)))
        out.append(("liggghts", "serial", 1, lambda: runner.run_liggghts(case, 1)))
        out.append(("yade", "serial", 1, lambda: runner.run_yade(case, 1)))
    elif case.startswith("bulk"):
        for t in (1, 2):
            out.append(("cordem", f"threads{t}", t, lambda t=t: runner.run_cordem(case, t, [])))
            if runner.baseline and t == 1:
                out.append(("cordem", "baseline", 1, lambda: runner.run_cordem(case, 1, [], binary=runner.baseline)))
            out.append(("liggghts", "serial" if t == 1 else f"mpi{t}", t, lambda t=t: runner.run_liggghts(case, t)))
            # Yade takes about a minute to build 50k bodies; its 2-thread figure is taken at 10k only.
            if t == 1 or case == "bulk10k":
                out.append(("yade", f"threads{t}", t, lambda t=t: runner.run_yade(case, t)))
    elif case.startswith("touch"):
        out.append(("cordem", "threads1", 1, lambda: runner.run_cordem(case, 1, [])))
        if runner.baseline:
            out.append(("cordem", "baseline", 1, lambda: runner.run_cordem(case, 1, [], binary=runner.baseline)))
        out.append(("liggghts", "serial", 1, lambda: runner.run_liggghts(case, 1)))
        out.append(("yade", "threads1", 1, lambda: runner.run_yade(case, 1)))
    elif case == "rig":
        if runner.collide_has_fast_forward_switch():
            out.append(("cordem", "fast_forward_off", 1, lambda: runner.run_rig(["--no-fast-forward"])))
            out.append(("cordem", "fast_forward_on", 1, runner.run_rig))
        else:
            out.append(("cordem", "rig_given_a_beta", 1, runner.run_rig))
        out.append(("liggghts", "serial", 1, lambda: runner.run_liggghts(case, 1)))
    return out


def physics(runner, cases, friction=scenes.FRICTION):
    """COR and contact duration of the two collision scenes, from each code's own output."""
    rows = []

    def analyse(code, variant, case, cmd, cwd=None):
        p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            rows.append({"case": case, "code": code, "variant": variant, "note": p.stdout.strip()[-300:]})
            return
        c = json.loads(p.stdout)["collisions"][0]
        rows.append({"case": case, "code": code, "variant": variant,
                     "cor_kinematic_centroid": c["cor"]["kinematic_centroid"], "cor_energetic": c["cor"]["energetic"],
                     "cor_energetic_direct_work": c["cor"]["energetic_direct_work"],
                     "contact_duration_s": c["contact"]["duration_s"],
                     "peak_normal_force_N": c["contact"]["peak_normal_force_N"], "max_pairs": c["contact"]["max_pairs"]})

    for case in [c for c in ("spheres", "clumps") if c in cases]:
        steps = PHYSICS_STEPS[case]
        scene = scenes.cordem_scene(runner.work, case, runner.cases[case], steps, physics=True)
        cordem_variants = [("default", [])]
        if case == "clumps":
            # cordem's alternative damping mass, close to Yade's (each sphere's share of the grain's mass).
            cordem_variants.append(("effective_mass=sphere_share", ["contact.effective_mass=sphere_share"]))
            cordem_variants.append(("preset=liggghts", ["contact.preset=liggghts"]))
        for variant, sets in cordem_variants:
            out = os.path.join(runner.work, "out", f"physics_{case}_{len(rows)}")
            shutil.rmtree(out, ignore_errors=True)
            cmd = [runner.cordem, "simulate", scene, "--out", out, "--quiet"]
            for s in sets:
                cmd += ["--set", s]
            subprocess.run(cmd, check=True)
            analyse("cordem", variant, case, [runner.cordem, "analyze", out, "--json", "--friction", str(friction)])
        lig = f"in.{case}_physics"
        subprocess.run(["liggghts", "-in", lig, "-log", "none", "-echo", "none"], cwd=runner.work, check=True,
                       stdout=subprocess.DEVNULL, env=runner.env)
        analyse("liggghts", "default", case,
                [runner.cordem, "analyze", "--format", "liggghts", lig, "--json", "--friction", str(friction)], cwd=runner.work)
        if "yade" not in runner.codes:
            continue
        y = runner.run_yade(case, 1, physics=True)
        rows.append({"case": case, "code": "yade", "variant": "default",
                     "cor_kinematic_centroid": y["cor_kinematic_centroid"], "contact_duration_s": y["contact_duration_s"],
                     "note": f"member mass {y['member_mass_kg']:.4g} kg in Yade's damping, clump {y['clump_mass_kg']:.4g} kg"
                     if y.get("member_mass_kg") else ""})
    if "rig" in cases:
        rows += rig_physics(runner)
    return rows


def rig_physics(runner):
    """Impact (speed, angle below the horizontal) and the horizontal velocity after the collision, grain 1."""
    rows = []
    j = runner.last_rig or json.loads(subprocess.run(rig_command(runner.cordem) + ["--json"], check=True,
                                                     stdout=subprocess.PIPE, text=True).stdout)
    rows.append({"case": "rig", "code": "cordem", "variant": "default", "impact_speed_m_s": j["impact"]["velocity_m_s"],
                 "impact_angle_deg": j["impact"]["angle_deg"], "vx_after_m_s": j["post"]["grain1"]["v"][0],
                 "cor_energetic": j["cor"]["energetic"], "contact_duration_s": j["contact"]["duration_s"]})
    subprocess.run(["liggghts", "-in", "in.rig_physics", "-log", "none", "-echo", "none"], cwd=runner.work, check=True,
                   stdout=subprocess.DEVNULL, env=runner.env)
    samples = []
    for block in open(os.path.join(runner.work, "rig_bodies.dump")).read().split("ITEM: TIMESTEP")[1:]:
        lines = block.splitlines()
        step = int(lines[1])
        body = {int(float(l.split()[0])): [float(v) for v in l.split()[1:]] for l in lines[lines.index(
            next(l for l in lines if l.startswith("ITEM: ENTRIES"))) + 1:] if l.strip()}
        if 1 in body:
            samples.append((step, body[1]))
    # The grains touch where grain 1's horizontal velocity first drops by more than 5 %: impact = the sample before.
    k = next((i for i in range(1, len(samples)) if samples[i][1][3] < 0.95 * samples[i - 1][1][3]
              and samples[i - 1][1][3] > 0.1), None)
    row = {"case": "rig", "code": "liggghts", "variant": "default"}
    if k is None:
        row["note"] = "no grain-grain collision seen in the LIGGGHTS rig run"
    else:
        dt = runner.cases["rig"]["time_step"]
        vx, vz = samples[k - 1][1][3], samples[k - 1][1][5]
        # cordem's post-collision velocity is the camera's, 0.5-2.5 ms after separation: take 1.5 ms after impact.
        after = next((v for step, v in samples[k:] if (step - samples[k - 1][0]) * dt >= 1.5e-3), samples[-1][1])
        row.update(impact_speed_m_s=math.hypot(vx, samples[k - 1][1][4], vz), impact_angle_deg=math.degrees(math.atan2(-vz, vx)),
                   vx_after_m_s=after[3], note=f"impact at t = {samples[k - 1][0] * dt:.4f} s")
    rows.append(row)
    return rows


def memory_rows(summary, runs, cases):
    """Bytes per sphere (50k minus 10k bulk) and per contact (dense minus sparse 10k lattice), peak RSS, 1 thread."""
    def rss(case, code):
        for s in summary:
            if (s["case"], s["code"], s["threads"]) == (case, code, 1) and s.get("median_rss_kb") \
                    and s["variant"] != "fast_forward_on":
                return s["median_rss_kb"]
        return None

    def contacts(case, code):
        counts = [r["contacts"] for r in runs if (r["case"], r["code"]) == (case, code) and r.get("contacts")]
        return statistics.median(counts) if counts else None

    rows = []
    for code in ("cordem", "liggghts", "yade"):
        r10, r50, rt = rss("bulk10k", code), rss("bulk50k", code), rss("touch10k", code)
        if r10 is None:
            continue
        row = {"code": code, "rss_kb_bulk10k": r10, "rss_kb_bulk50k": r50, "rss_kb_touch10k": rt}
        if r50 is not None:
            row["bytes_per_sphere"] = 1024.0 * (r50 - r10) / (cases["bulk50k"]["particles"] - cases["bulk10k"]["particles"])
        n = contacts("touch10k", code)
        if rt is not None and n:
            row["contacts_touch10k"] = n
            row["bytes_per_contact"] = 1024.0 * (rt - r10) / n
        rows.append(row)
    return rows


def write_csv(path, rows, header):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cordem", required=True, help="cordem binary")
    ap.add_argument("--work", default=os.path.join(ROOT, "results", "bench-scenarios"), help="scratch folder")
    ap.add_argument("--results", default=os.path.join(ROOT, "bench", "results", machine_name()))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cases", default="spheres,clumps,bulk10k,bulk50k,touch10k,rig")
    ap.add_argument("--scale", type=float, default=1.0, help="multiplies the timed step counts (quick checks)")
    ap.add_argument("--fast-forward-key", default="simulation.fast_forward",
                    help="scene key of cordem's free-flight fast-forward (--set KEY=false/true)")
    ap.add_argument("--codes", default="cordem,liggghts,yade", help="the codes to time (e.g. cordem,liggghts)")
    ap.add_argument("--cpu", action="store_true",
                    help="also measure the loops' CPU seconds (cordem's cpu_s, else perf stat differences)")
    ap.add_argument("--baseline", help="a second cordem binary (e.g. the previous revision), timed in the same run")
    ap.add_argument("--no-physics", action="store_true")
    ap.add_argument("--revision", default="", help="cordem revision, recorded in the CSVs")
    args = ap.parse_args()

    os.makedirs(args.work, exist_ok=True)
    cases = scenes.make_states(args.work, os.path.join(ROOT, "data", "grain", "wedge_maize_42.csv"), RIG)
    json.dump(cases, open(os.path.join(args.work, "cases.json"), "w"), indent=1)
    offsets = {}
    for case, info in cases.items():
        if "domain" in info:  # LIGGGHTS clumps: measure the insertion offset once (scenes.py, INSERT_SEED)
            probe = scenes.liggghts_probe(args.work, case, info)
            subprocess.run(["liggghts", "-in", os.path.basename(probe), "-log", "none", "-echo", "none"], cwd=args.work,
                           check=True, stdout=subprocess.DEVNULL)
            offsets[case] = scenes.read_probe(args.work, case)
    json.dump(offsets, open(os.path.join(args.work, scenes.OFFSET_FILE), "w"))
    for case, info in cases.items():
        steps = max(10, int(STEPS[case] * args.scale))
        if case != "rig":  # cordem's rig is `cordem collide`
            scenes.cordem_scene(args.work, case, info, steps)
        # The same input with a one-step timed run: its set-up CPU.
        if args.cpu and (case in ("spheres", "clumps") or case.startswith("touch")):
            scenes.liggghts_input(args.work, case, info, 2)
            os.replace(os.path.join(args.work, f"in.{case}"), os.path.join(args.work, f"in.{case}_setup"))
        scenes.liggghts_input(args.work, case, info, steps)
        if case in PHYSICS_STEPS:
            scenes.cordem_scene(args.work, case, info, PHYSICS_STEPS[case], physics=True)
            scenes.liggghts_input(args.work, case, info, PHYSICS_STEPS[case], physics=True)
        if case == "rig":
            scenes.liggghts_input(args.work, case, info, steps, physics=True)
    runner = Runner(args)
    ff = runner.detect_fast_forward(args.fast_forward_key)
    runner.exact_free_flight = runner.detect_exact_free_flight()
    print(f"fast-forward switch {args.fast_forward_key}: {'found' if ff else 'not in this cordem; one cordem setting timed'}")

    date = datetime.date.today().isoformat()
    machine = machine_name()
    selected = args.cases.split(",")
    plan = [(case, v) for case in selected for v in variants(runner, case) if v[0] in runner.codes]
    runs = []
    for rep in range(args.repeats):
        for case, (code, variant, threads, fn) in plan:
            load = load1()
            r = fn()
            row = {"date": date, "machine": machine, "revision": args.revision, "case": case, "code": code, "variant": variant, "threads": threads,
                   "repeat": rep + 1, "load1_before": load, **r}
            if r.get("steps"):
                row["ns_per_step"] = 1e9 * r["run_s"] / r["steps"]
                row["ns_per_particle_step"] = row["ns_per_step"] / cases.get(case, {}).get("particles", 1)
            if r.get("sim_s"):
                row["wall_per_simulated_s"] = r["run_s"] / r["sim_s"]
            runs.append(row)
            print(f"[{rep + 1}/{args.repeats}] {case:8s} {code:8s} {variant:18s} {r['run_s']:9.4f} s "
                  f"({row.get('ns_per_step', float('nan')):10.1f} ns/step, load {load:.2f})", flush=True)

    summary = []
    for case, (code, variant, threads, _) in plan:
        mine = [r for r in runs if (r["case"], r["code"], r["variant"]) == (case, code, variant)]
        if not mine:
            continue
        s = {"date": date, "machine": machine, "revision": args.revision, "case": case, "code": code, "variant": variant, "threads": threads,
             "repeats": len(mine), "median_run_s": statistics.median(r["run_s"] for r in mine),
             "median_rss_kb": statistics.median(r["rss_kb"] for r in mine) if mine[0]["rss_kb"] else None,
             "median_load1": statistics.median(r["load1_before"] for r in mine)}
        for key in ("ns_per_step", "ns_per_particle_step", "wall_per_simulated_s", "steps", "cpu_s"):
            if mine[0].get(key) is not None:
                s[key] = statistics.median(r[key] for r in mine)
        summary.append(s)
    # Ratios cordem/peer at the same thread count, per simulated second (ns/step where both take every step).
    for s in summary:
        if s["code"] != "cordem" or "wall_per_simulated_s" not in s:
            continue
        for p in summary:
            if p["case"] == s["case"] and p["code"] != "cordem" and p["threads"] == s["threads"]:
                s[f"ratio_vs_{p['code']}"] = s["wall_per_simulated_s"] / p["wall_per_simulated_s"]
                if s.get("cpu_s") and p.get("cpu_s"):
                    s[f"cpu_ratio_vs_{p['code']}"] = s["cpu_s"] / p["cpu_s"]

    os.makedirs(args.results, exist_ok=True)
    stem = os.path.join(args.results, f"peers_{date}")
    run_cols = ["date", "machine", "revision", "case", "code", "variant", "threads", "repeat", "steps", "sim_s", "run_s", "cpu_s",
                "ns_per_step", "ns_per_particle_step", "wall_per_simulated_s", "process_s", "rss_kb", "contacts",
                "load1_before"]
    write_csv(stem + "_runs.csv", runs, run_cols)
    sum_cols = ["date", "machine", "revision", "case", "code", "variant", "threads", "repeats", "steps", "median_run_s", "ns_per_step",
                "ns_per_particle_step", "wall_per_simulated_s", "ratio_vs_liggghts", "ratio_vs_yade", "cpu_s",
                "cpu_ratio_vs_liggghts", "median_rss_kb",
                "median_load1"]
    write_csv(stem + "_summary.csv", summary, sum_cols)

    print(f"\n{'case':8s} {'code':8s} {'variant':18s} {'thr':>3s} {'median s':>9s} {'ns/step':>10s} {'ns/p-step':>9s} "
          f"{'/LIGGGHTS':>9s} {'/Yade':>8s} {'cpu s':>9s} {'cpu/LIG':>9s}")
    for s in summary:
        def fmt(key, spec):
            return format(s[key], spec) if s.get(key) is not None else "-".rjust(int(spec.split(".")[0]))
        print(f"{s['case']:8s} {s['code']:8s} {s['variant']:18s} {s['threads']:3d} {s['median_run_s']:9.4f} "
              f"{fmt('ns_per_step', '10.1f')} {fmt('ns_per_particle_step', '9.1f')} {fmt('ratio_vs_liggghts', '9.4f')} "
              f"{fmt('ratio_vs_yade', '8.4f')} {fmt('cpu_s', '9.4f')} {fmt('cpu_ratio_vs_liggghts', '9.4f')}")

    memory = memory_rows(summary, runs, cases)
    for r in memory:
        r.update(date=date, machine=machine, revision=args.revision)
    write_csv(stem + "_memory.csv", memory, ["date", "machine", "revision", "code", "bytes_per_sphere", "bytes_per_contact",
                                              "contacts_touch10k", "rss_kb_bulk10k", "rss_kb_bulk50k", "rss_kb_touch10k"])
    if memory:
        print(f"\n{'code':8s} {'B/sphere':>9s} {'B/contact':>9s}  (peak RSS, 1 thread: 50k - 10k spheres; dense - sparse 10k)")
        for r in memory:
            bs, bc = r.get("bytes_per_sphere"), r.get("bytes_per_contact")
            print(f"{r['code']:8s} {bs if bs is None else format(bs, '9.0f')!s:>9} {bc if bc is None else format(bc, '9.0f')!s:>9}")

    if not args.no_physics and {"spheres", "clumps", "rig"} & set(selected):
        rows = physics(runner, selected)
        for r in rows:
            r.update(date=date, machine=machine, revision=args.revision)
        phys_cols = ["date", "machine", "revision", "case", "code", "variant", "cor_kinematic_centroid", "cor_energetic",
                     "cor_energetic_direct_work", "contact_duration_s", "peak_normal_force_N", "max_pairs",
                     "impact_speed_m_s", "impact_angle_deg", "vx_after_m_s", "note"]
        write_csv(stem + "_physics.csv", rows, phys_cols)
        print()
        for r in rows:
            values = " ".join(f"{k}={format(r[k], '.4g') if isinstance(r[k], float) else r[k]}" for k in phys_cols[6:]
                              if r.get(k) not in (None, ""))
            print(f"{r['case']:8s} {r['code']:8s} {r['variant']:28s} {values}")
    print(f"\nwrote {stem}_*.csv")


if __name__ == "__main__":
    main()
