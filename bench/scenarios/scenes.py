# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""Writes the shared initial states of the peer scenarios and, from them, the cordem, LIGGGHTS and Yade inputs.

Every number a code starts from is written once here, into state CSVs; the three codes' inputs are produced
from those CSVs (Yade reads them itself), so a difference between the codes is never a difference of input.
"""
import csv
import json
import math
import os
import random
import shutil
import tomllib

# Materials of Wang et al. (2020), Table 2, from the project's one copy; e = 0.5 for every maize pair.
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "paper", "parameters.toml"),
          "rb") as _f:
    PAPER = tomllib.load(_f)
_MAIZE = PAPER["materials"]["maize"]
DENSITY = _MAIZE["density"]
POISSON = _MAIZE["poisson_ratio"]
SHEAR_MODULUS = _MAIZE["shear_modulus"]
YOUNGS_MODULUS = 2.0 * SHEAR_MODULUS * (1.0 + POISSON)
RESTITUTION = 0.5
FRICTION = PAPER["interactions"]["maize_maize"]["static_friction"]
ROLLING_FRICTION = PAPER["interactions"]["maize_maize"]["rolling_friction"]
# The rig's plates and their pair with maize.
_STEEL = PAPER["materials"]["galvanized_steel"]
STEEL_YOUNGS_MODULUS = 2.0 * _STEEL["shear_modulus"] * (1.0 + _STEEL["poisson_ratio"])
STEEL_POISSON = _STEEL["poisson_ratio"]
STEEL_RESTITUTION = PAPER["interactions"]["maize_galvanized_steel"]["restitution"]
STEEL_FRICTION = PAPER["interactions"]["maize_galvanized_steel"]["static_friction"]
STEEL_ROLLING_FRICTION = PAPER["interactions"]["maize_galvanized_steel"]["rolling_friction"]
STEP_FRACTION = 0.05  # of the Rayleigh step of the smallest sphere, for every case

SPHERE_RADIUS = 0.004       # case 1
SPHERE_SPEED = 0.5          # each, so 1 m/s closing speed (cases 1 and 2)
START_GAP = 1e-4            # surface gap at t = 0 (cases 1 and 2)
BULK_RADIUS = 0.002         # case 3
BULK_SPACING = 2.2 * BULK_RADIUS
BULK_JITTER = 0.1 * BULK_RADIUS
BULK_SEED = 42


def rayleigh_step(radius):
    return math.pi * radius * math.sqrt(DENSITY / SHEAR_MODULUS) / (0.1631 * POISSON + 0.8766)


def quat_rotate(q, v):
    w, x, y, z = q
    # v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z)
    ux = (y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0])
    uux = (y * ux[2] - z * ux[1], z * ux[0] - x * ux[2], x * ux[1] - y * ux[0])
    return tuple(v[i] + 2.0 * w * ux[i] + 2.0 * uux[i] for i in range(3))


def read_template(path):
    """Spheres (x, y, z, r) of a cordem template CSV: principal frame, origin at the centre of mass."""
    rows = [line for line in open(path) if line.strip() and not line.startswith("#")]
    reader = csv.DictReader(rows)
    spheres = [tuple(float(row[k]) for k in ("x", "y", "z", "r")) for row in reader]
    volume = moments = None
    for line in open(path):
        if line.startswith("# principal moments per unit density"):
            moments = [float(v) for v in line.split(":")[1].split()[:3]]
        if line.startswith("# volume of the union"):
            volume = float(line.split(":")[1].split()[0])
    return spheres, volume, moments


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for row in rows:
            w.writerow([repr(v) if isinstance(v, float) else v for v in row])


def read_state(path):
    with open(path) as f:
        return [{k: (float(v) if k not in ("id", "template") else v) for k, v in row.items()} for row in csv.DictReader(f)]


STATE_HEADER = ["id", "template", "radius", "x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz"]


# ---- shared states -------------------------------------------------------------------------------------------

def make_states(work, template_csv, rig=None):
    """Writes state_<case>.csv (and template.csv) under work; returns the case descriptions."""
    spheres, volume, moments = read_template(template_csv)
    shutil.copyfile(template_csv, os.path.join(work, "template.csv"))
    cases = {}

    d = SPHERE_RADIUS + 0.5 * START_GAP
    write_csv(os.path.join(work, "state_spheres.csv"), STATE_HEADER, [
        ["1", "", SPHERE_RADIUS, -d, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, SPHERE_SPEED, 0.0, 0.0],
        ["2", "", SPHERE_RADIUS, d, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -SPHERE_SPEED, 0.0, 0.0]])
    cases["spheres"] = {"time_step": STEP_FRACTION * rayleigh_step(SPHERE_RADIUS), "particles": 2}

    # Grain 2 is grain 1 turned 180 deg about z: the same end of each grain leads, centres on the x axis.
    reach = max(s[0] + s[3] for s in spheres)
    d = reach + 0.5 * START_GAP
    write_csv(os.path.join(work, "state_clumps.csv"), STATE_HEADER, [
        ["1", "grain", 0.0, -d, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, SPHERE_SPEED, 0.0, 0.0],
        ["2", "grain", 0.0, d, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -SPHERE_SPEED, 0.0, 0.0]])
    rmin = min(s[3] for s in spheres)
    cases["clumps"] = {"time_step": STEP_FRACTION * rayleigh_step(rmin), "particles": 2, "spheres": len(spheres),
                       "mass": DENSITY * volume, "moments": [DENSITY * m for m in moments],
                       "domain": [[-0.15, -0.02, -0.02], [0.15, 0.02, 0.02]]}

    for n in (10000, 50000):
        side = math.ceil(n ** (1.0 / 3.0))
        rng = random.Random(BULK_SEED)
        rows = []
        # Lattice centres keep one radius from the side walls and floor even at full jitter: no initial overlap.
        for k in range(side):
            for j in range(side):
                for i in range(side):
                    if len(rows) == n:
                        break
                    x = (i + 0.5) * BULK_SPACING + rng.uniform(-BULK_JITTER, BULK_JITTER)
                    y = (j + 0.5) * BULK_SPACING + rng.uniform(-BULK_JITTER, BULK_JITTER)
                    z = BULK_RADIUS + BULK_JITTER + k * BULK_SPACING + rng.uniform(-BULK_JITTER, BULK_JITTER)
                    rows.append([str(len(rows) + 1), "", BULK_RADIUS, x, y, z, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        write_csv(os.path.join(work, f"state_bulk{n // 1000}k.csv"), STATE_HEADER, rows)
        layers = math.ceil(n / side ** 2)
        cases[f"bulk{n // 1000}k"] = {"time_step": STEP_FRACTION * rayleigh_step(BULK_RADIUS), "particles": n,
                                      "box": [side * BULK_SPACING, side * BULK_SPACING, (layers + 1) * BULK_SPACING]}
    # Dense variant for the contact cost and memory per contact: a perfect lattice of pitch 2R(1 - 1e-4), every
    # sphere pressing 0.4 um into its (up to six) neighbours and the walls: about 3 contacts per sphere.
    pitch = 2.0 * BULK_RADIUS * (1.0 - 1e-4)
    for n in (10000, 20000):
        side = math.ceil(n ** (1.0 / 3.0))
        rows = []
        for k in range(side):
            for j in range(side):
                for i in range(side):
                    if len(rows) < n:
                        rows.append([str(len(rows) + 1), "", BULK_RADIUS, (i + 0.5) * pitch, (j + 0.5) * pitch,
                                     (k + 0.5) * pitch, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        write_csv(os.path.join(work, f"state_touch{n // 1000}k.csv"), STATE_HEADER, rows)
        cases[f"touch{n // 1000}k"] = {"time_step": STEP_FRACTION * rayleigh_step(BULK_RADIUS), "particles": n,
                                       "box": [side * pitch, side * pitch, (math.ceil(n / side ** 2) + 1) * pitch]}

    if rig:
        make_rig(work, spheres, rig["a_mm"] * 1e-3, rig["beta_deg"])
        cases["rig"] = dict(cases["clumps"], time_step=RIG_TIME_STEP,
                            domain=[[-0.16, -0.05, -0.25], [0.16, 0.05, 0.12]])
    return cases


# The paper's rig as `cordem collide --mode rig` builds it (docs/collision-test.md, src/scene/rig_geometry.cpp):
# trestle width b, plate lower end to shaft c, plate thickness d, plate width; the paper's time step.
RIG_B, RIG_C, RIG_D, RIG_PLATE_WIDTH = 0.130, 0.072, 0.012, 0.06
RIG_TIME_STEP = PAPER["simulation"]["time_step"]
MIRROR = ((-1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def mat_vec(m, v):
    return tuple(sum(m[i][k] * v[k] for k in range(3)) for i in range(3))


def mat_mul(a, b):
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def from_columns(c0, c1, c2):
    return tuple((c0[i], c1[i], c2[i]) for i in range(3))


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def quat_from_matrix(m):
    """(w, x, y, z) of a rotation matrix, from its largest component (stable near 180 deg turns)."""
    t = m[0][0] + m[1][1] + m[2][2]
    if t > max(m[0][0], m[1][1], m[2][2]):
        w = math.sqrt(1.0 + t) / 2.0
        q = (w, (m[2][1] - m[1][2]) / (4 * w), (m[0][2] - m[2][0]) / (4 * w), (m[1][0] - m[0][1]) / (4 * w))
    else:
        i = max(range(3), key=lambda k: m[k][k])
        j, k = (i + 1) % 3, (i + 2) % 3
        r = math.sqrt(1.0 + m[i][i] - m[j][j] - m[k][k]) / 2.0
        v = [0.0, 0.0, 0.0]
        v[i] = r
        v[j] = (m[j][i] + m[i][j]) / (4 * r)
        v[k] = (m[k][i] + m[i][k]) / (4 * r)
        q = ((m[k][j] - m[j][k]) / (4 * r), *v)
    return q if q[0] >= 0 else tuple(-c for c in q)


def template_reflection(spheres):
    """A body-frame axis reflection that maps the template onto itself (the mirrored grain is then a rotation)."""
    for axis in range(3):
        flip = [1.0, 1.0, 1.0]
        flip[axis] = -1.0
        mapped = sorted(tuple(round(c * f, 9) for c, f in zip(sph[:3], flip)) + (round(sph[3], 9),) for sph in spheres)
        if mapped == sorted(tuple(round(c, 9) for c in sph) for sph in spheres):
            return tuple(tuple(flip[i] if i == j else 0.0 for j in range(3)) for i in range(3))
    raise RuntimeError("the grain template has no axis mirror symmetry")


def write_box_stl(path, center, axes, size):
    corners = {}
    for sx in (-1, 1):
        for sy in (-1, 1):
            for sz in (-1, 1):
                corners[(sx, sy, sz)] = tuple(center[i] + 0.5 * (sx * size[0] * axes[0][i] + sy * size[1] * axes[1][i]
                                                                  + sz * size[2] * axes[2][i]) for i in range(3))
    faces = []
    for k in range(3):
        for sign in (-1, 1):
            i, j = [a for a in range(3) if a != k]
            quad = []
            for si, sj in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                key = [0, 0, 0]
                key[k], key[i], key[j] = sign, si, sj
                quad.append(corners[tuple(key)])
            outward = tuple(sign * axes[k][c] for c in range(3))
            if dot(cross([quad[1][c] - quad[0][c] for c in range(3)], [quad[2][c] - quad[0][c] for c in range(3)]), outward) < 0:
                quad.reverse()
            faces += [(outward, quad[0], quad[1], quad[2]), (outward, quad[0], quad[2], quad[3])]
    with open(path, "w") as f:
        f.write("solid box\n")
        for n, a, b, c in faces:
            f.write(f"facet normal {n[0]!r} {n[1]!r} {n[2]!r}\nouter loop\n")
            for v in (a, b, c):
                f.write(f"vertex {v[0]!r} {v[1]!r} {v[2]!r}\n")
            f.write("endloop\nendfacet\n")
        f.write("endsolid box\n")


def make_rig(work, spheres, a, beta_deg):
    """Start state of the rig collision test (state_rig.csv) and its two plates (plate_left/right.stl)."""
    beta = math.radians(beta_deg)
    downhill = (math.cos(beta), 0.0, -math.sin(beta))
    normal = (math.sin(beta), 0.0, math.cos(beta))
    lower_end = tuple(v + RIG_C * d for v, d in zip((-0.5 * RIG_B, 0.0, 0.0), downhill))
    # Lying on the broad face, long axis down the slope, narrow end first (the collide defaults).
    rotation = from_columns(downhill, cross(normal, downhill), normal)
    height = -min(dot(mat_vec(rotation, sph[:3]), normal) - sph[3] for sph in spheres)
    left = tuple(lower_end[i] - a * downhill[i] + height * normal[i] for i in range(3))
    right = mat_vec(MIRROR, left)
    rotation_right = mat_mul(mat_mul(MIRROR, rotation), template_reflection(spheres))
    rows = []
    for k, (pos, rot) in enumerate(((left, rotation), (right, rotation_right)), 1):
        rows.append([str(k), "grain", 0.0, *pos, *quat_from_matrix(rot), 0.0, 0.0, 0.0])
    write_csv(os.path.join(work, "state_rig.csv"), STATE_HEADER, rows)
    reach = max(math.sqrt(dot(sph[:3], sph[:3])) + sph[3] for sph in spheres)
    length = a + 2.0 * reach + 0.02
    for name, m in (("plate_left", ((1, 0, 0), (0, 1, 0), (0, 0, 1))), ("plate_right", MIRROR)):
        u, n = mat_vec(m, downhill), mat_vec(m, normal)
        end = mat_vec(m, lower_end)
        center = tuple(end[i] - 0.5 * length * u[i] - 0.5 * RIG_D * n[i] for i in range(3))
        write_box_stl(os.path.join(work, f"{name}.stl"), center, (u, cross(n, u), n), (length, RIG_PLATE_WIDTH, RIG_D))


def is_bulk(case):
    return case.startswith(("bulk", "touch"))


# ---- cordem ----------------------------------------------------------------------------------------------------

def cordem_scene(work, case, info, steps, physics=False):
    state = read_state(os.path.join(work, f"state_{case}.csv"))
    dt = info["time_step"]
    bulk = is_bulk(case)
    out = [f"# Generated by bench/scenarios/scenes.py from state_{case}.csv.",
           "[simulation]",
           f"duration = {steps * dt!r}",
           f"time_step = {dt!r}",
           "gravity = [0.0, 0.0, -9.81]" if bulk else "gravity = [0.0, 0.0, 0.0]",
           "threads = 1", "",
           "[materials.maize]", f"density = {DENSITY!r}", f"poisson_ratio = {POISSON!r}",
           f"shear_modulus = {SHEAR_MODULUS!r}", "",
           "[[interactions]]", 'materials = ["maize", "maize"]', f"restitution = {RESTITUTION!r}",
           f"static_friction = {FRICTION!r}", f"rolling_friction = {ROLLING_FRICTION!r}", ""]
    if case == "clumps":
        out += ["[templates.grain]", 'csv = "template.csv"', ""]
    if bulk:
        lx, ly, _ = info["box"]
        for point, normal in (([0, 0, 0], [0, 0, 1]), ([0, 0, 0], [1, 0, 0]), ([lx, 0, 0], [-1, 0, 0]),
                              ([0, 0, 0], [0, 1, 0]), ([0, ly, 0], [0, -1, 0])):
            out += ["[[walls]]", 'type = "plane"', 'material = "maize"',
                    f"point = [{float(point[0])!r}, {float(point[1])!r}, {float(point[2])!r}]",
                    f"normal = [{float(normal[0])}, {float(normal[1])}, {float(normal[2])}]", ""]
    for b in state:
        out.append("[[bodies]]")
        out.append(f"id = {b['id']}")
        out.append(f'template = "{b["template"]}"' if b["template"] else f"radius = {b['radius']!r}")
        out.append('material = "maize"')
        out.append(f"position = [{b['x']!r}, {b['y']!r}, {b['z']!r}]")
        if any(b[k] != 0.0 for k in ("vx", "vy", "vz")):
            out.append(f"velocity = [{b['vx']!r}, {b['vy']!r}, {b['vz']!r}]")
        if b["qw"] != 1.0:
            out.append(f"orientation = [{b['qw']!r}, {b['qx']!r}, {b['qy']!r}, {b['qz']!r}]")
    out += ["", "[output]"]
    if physics:
        # Every step through the collision, so the analyser sees the whole contact.
        out += [f"interval = {dt!r}", 'trigger = "never"', "final_checkpoint = false"]
    else:
        # Contacts are written at the two samples (start, end) of touch10k only: its contact count, for the memory
        # per contact. touch20k times the stepping: writing its 2 x 61,000 contact rows would add a third.
        contacts = "true" if case == "touch10k" else "false"
        out += [f"interval = {steps * dt!r}", 'trigger = "never"', "bodies = false", f"contacts = {contacts}",
                "final_checkpoint = false"]
    name = os.path.join(work, f"cordem_{case}{'_physics' if physics else ''}.toml")
    open(name, "w").write("\n".join(out) + "\n")
    return name


# ---- LIGGGHTS --------------------------------------------------------------------------------------------------

LIGGGHTS_MODEL = "model hertz tangential history rolling_friction cdt"


def liggghts_common(lo, hi, dt, types):
    return [
        "atom_style      granular", "atom_modify     map array", "boundary        f f f", "newton          off",
        "communicate     single vel yes", "units           si", "processors      * * *",
        f"region          domain block {lo[0]!r} {hi[0]!r} {lo[1]!r} {hi[1]!r} {lo[2]!r} {hi[2]!r} units box",
        f"create_box      {types} domain",
        f"neighbor        {0.1 * BULK_RADIUS!r} bin", "neigh_modify    delay 0"]


def liggghts_head(extent, dt, rig=False):
    lo, hi = extent
    if rig:  # type 1 maize, type 2 galvanized steel (Wang et al. 2020, Table 2)
        return liggghts_common(lo, hi, dt, 2) + [
            "hard_particles  yes",  # LIGGGHTS refuses E > 1e9 Pa in SI units without it (the steel)
            f"fix             m1 all property/global youngsModulus peratomtype {YOUNGS_MODULUS!r} {STEEL_YOUNGS_MODULUS!r}",
            f"fix             m2 all property/global poissonsRatio peratomtype {POISSON!r} {STEEL_POISSON!r}",
            f"fix             m3 all property/global coefficientRestitution peratomtypepair 2 {RESTITUTION!r} "
            f"{STEEL_RESTITUTION!r} {STEEL_RESTITUTION!r} {STEEL_RESTITUTION!r}",
            f"fix             m4 all property/global coefficientFriction peratomtypepair 2 {FRICTION!r} "
            f"{STEEL_FRICTION!r} {STEEL_FRICTION!r} {STEEL_FRICTION!r}",
            f"fix             m5 all property/global coefficientRollingFriction peratomtypepair 2 {ROLLING_FRICTION!r} "
            f"{STEEL_ROLLING_FRICTION!r} {STEEL_ROLLING_FRICTION!r} {STEEL_ROLLING_FRICTION!r}",
            f"pair_style      gran {LIGGGHTS_MODEL}", "pair_coeff      * *", f"timestep        {dt!r}"]
    return liggghts_common(lo, hi, dt, 1) + [
        f"fix             m1 all property/global youngsModulus peratomtype {YOUNGS_MODULUS!r}",
        f"fix             m2 all property/global poissonsRatio peratomtype {POISSON!r}",
        f"fix             m3 all property/global coefficientRestitution peratomtypepair 1 {RESTITUTION!r}",
        f"fix             m4 all property/global coefficientFriction peratomtypepair 1 {FRICTION!r}",
        f"fix             m5 all property/global coefficientRollingFriction peratomtypepair 1 {ROLLING_FRICTION!r}",
        f"pair_style      gran {LIGGGHTS_MODEL}", "pair_coeff      * *", f"timestep        {dt!r}"]


# LIGGGHTS inserts a clump only at a random point of a region of at least 1e-10 m^3. The point is the region's
# lower corner plus a fixed multiple of its size for a given seed, so one probe run measures that offset and
# the regions are then shifted by it: every grain starts exactly at its shared-state position.
INSERT_SEED = 32452867
INSERT_HALF = (5e-4, 5e-4, 5e-4)
OFFSET_FILE = "liggghts_insertion_offset.json"


def liggghts_template(work, info, atom_type=1):
    m = info["moments"]
    with open(os.path.join(work, "template.lig"), "w") as f:
        for x, y, z, r in read_template(os.path.join(work, "template.csv"))[0]:
            f.write(f"{x!r} {y!r} {z!r} {r!r}\n")
    return ["fix             ms all multisphere",
            f"fix             grain all particletemplate/multisphere 15485863 atom_type {atom_type} density constant "
            f"{DENSITY!r} nspheres {info['spheres']} ntry 1000000 spheres file template.lig scale 1.0 type 1 "
            f"mass {info['mass']!r} use_density inertia_tensor {m[0]!r} 0 0 {m[1]!r} 0 {m[2]!r}",
            "fix             pdd all particledistribution/discrete 32452843 1 grain 1.0"]


def insertion_offset(work, case):
    path = os.path.join(work, OFFSET_FILE)
    return json.load(open(path)).get(case, [0.0, 0.0, 0.0]) if os.path.exists(path) else [0.0, 0.0, 0.0]


def liggghts_grains(state, offset):
    lines = []
    for i, b in enumerate(state, 1):
        lo = [b[k] - offset[j] - INSERT_HALF[j] for j, k in enumerate("xyz")]
        hi = [b[k] - offset[j] + INSERT_HALF[j] for j, k in enumerate("xyz")]
        lines += [f"region          r{i} block {lo[0]!r} {hi[0]!r} {lo[1]!r} {hi[1]!r} {lo[2]!r} {hi[2]!r} units box",
                  f"fix             ins{i} all insert/pack seed {INSERT_SEED} distributiontemplate pdd "
                  f"vel constant {b['vx']!r} {b['vy']!r} {b['vz']!r} orientation constant "
                  f"{b['qw']!r} {b['qx']!r} {b['qy']!r} {b['qz']!r} insert_every once overlapcheck yes all_in no "
                  f"particles_in_region 1 region r{i}"]
    return lines


def liggghts_probe(work, case, info):
    """Input that only inserts the grains of case, at offset zero, and dumps their centres."""
    state = read_state(os.path.join(work, f"state_{case}.csv"))
    lines = liggghts_head(info["domain"], info["time_step"]) + liggghts_template(work, info)
    lines += liggghts_grains(state, [0.0, 0.0, 0.0])
    lines += ["compute         bx all multisphere property xcm",
              "dump            probe all local 1 probe.dump c_bx[1] c_bx[2] c_bx[3]",
              'dump_modify     probe format "%.17g %.17g %.17g"', "thermo          0", "run             1"]
    name = os.path.join(work, f"in.{case}_probe")
    open(name, "w").write("\n".join(lines) + "\n")
    return name


def read_probe(work, case):
    """Offset of the inserted centre from its region's centre; the same for every grain of the case."""
    state = read_state(os.path.join(work, f"state_{case}.csv"))
    text = open(os.path.join(work, "probe.dump")).read().split("ITEM: ENTRIES")[-1]
    centres = sorted(tuple(float(v) for v in line.split()) for line in text.splitlines()[1:] if line.strip())
    targets = sorted((b["x"], b["y"], b["z"]) for b in state)
    offsets = [[c[j] - t[j] for j in range(3)] for c, t in zip(centres, targets)]
    if len(centres) != len(targets) or any(abs(o[j] - offsets[0][j]) > 1e-9 for o in offsets for j in range(3)):
        raise RuntimeError(f"LIGGGHTS insertion offsets of {case} differ between grains: {offsets}")
    return offsets[0]


def liggghts_input(work, case, info, steps, physics=False):
    state = read_state(os.path.join(work, f"state_{case}.csv"))
    dt = info["time_step"]
    lines = [f"# Generated by bench/scenarios/scenes.py from state_{case}.csv."]
    # The first `run 1` does setup and (for clumps) the insertion; only the second run's loop time is counted.
    if case == "spheres":
        span = 0.3
        lines += liggghts_head(((-span, -0.01, -0.01), (span, 0.01, 0.01)), dt)
        for b in state:
            lines.append(f"create_atoms    1 single {b['x']!r} {b['y']!r} {b['z']!r} units box")
        for i, b in enumerate(state, 1):
            lines.append(f"set             atom {i} diameter {2 * b['radius']!r} density {DENSITY!r} "
                         f"vx {b['vx']!r} vy {b['vy']!r} vz {b['vz']!r}")
        lines.append("fix             integr all nve/sphere")
        if physics:
            lines += ["compute         cpgl all pair/gran/local id pos force contactPoint delta",
                      "dump            atoms all custom 1 atoms.dump id type mass radius x y z vx vy vz omegax omegay omegaz",
                      'dump_modify     atoms sort id format "%d %d' + " %.17g" * 11 + '"',
                      "dump            contacts all local 1 contacts.dump " + " ".join(f"c_cpgl[{k}]" for k in range(1, 17)),
                      'dump_modify     contacts format "' + " ".join(["%.17g"] * 16) + '"']
        lines += ["thermo          0", "run             1", f"run             {steps - 1}"]
    elif case == "clumps":
        lines += liggghts_head(info["domain"], dt)
        lines += liggghts_template(work, info)
        lines += liggghts_grains(state, insertion_offset(work, case))
        if physics:
            props = [("bid", "id_multisphere"), ("bm", "masstotal"), ("bx", "xcm"), ("bv", "vcm"), ("bw", "omega"),
                     ("bq", "quat"), ("bi", "inertia")]
            lines += [f"compute         {c} all multisphere property {p}" for c, p in props]
            lines += ["compute         cpgl all pair/gran/local pos id force delta contactPoint ms_id",
                      "dump            bodies all local 1 bodies.dump c_bid c_bm c_bx[1] c_bx[2] c_bx[3] c_bv[1] c_bv[2] c_bv[3] "
                      "c_bw[1] c_bw[2] c_bw[3] c_bq[1] c_bq[2] c_bq[3] c_bq[4] c_bi[1] c_bi[2] c_bi[3]",
                      'dump_modify     bodies format "%.0f' + " %.15g" * 17 + '"',
                      "dump            contacts all local 1 clump_contacts.dump " + " ".join(f"c_cpgl[{k}]" for k in range(1, 19)),
                      'dump_modify     contacts format "' + " ".join(["%.15g"] * 6 + ["%.0f"] * 3 + ["%.15g"] * 7 + ["%.0f"] * 2) + '"']
        lines += ["thermo          0", "run             1", f"run             {steps - 1}"]
    elif case == "rig":
        lines += liggghts_head(info["domain"], dt, rig=True)
        lines += ["fix             plate1 all mesh/surface file plate_left.stl type 2",
                  "fix             plate2 all mesh/surface file plate_right.stl type 2",
                  f"fix             plates all wall/gran {LIGGGHTS_MODEL} mesh n_meshes 2 meshes plate1 plate2",
                  "fix             gravity all gravity 9.81 vector 0.0 0.0 -1.0"]
        lines += liggghts_template(work, info)
        lines += liggghts_grains(state, insertion_offset(work, case))
        if physics:
            every = 20
            props = [("bid", "id_multisphere"), ("bx", "xcm"), ("bv", "vcm")]
            lines += [f"compute         {c} all multisphere property {p}" for c, p in props]
            lines += [f"dump            bodies all local {every} rig_bodies.dump c_bid c_bx[1] c_bx[2] c_bx[3] c_bv[1] c_bv[2] c_bv[3]",
                      'dump_modify     bodies format "%.0f' + " %.15g" * 6 + '"']
        lines += ["thermo          0", "run             1", f"run             {steps - 1}"]
    else:
        lx, ly, lz = info["box"]
        margin = BULK_SPACING
        lines += liggghts_head(((-margin, -margin, -margin), (lx + margin, ly + margin, lz + margin)), dt)
        lines = [l for l in lines if not l.startswith(("region", "create_box"))]
        data = os.path.join(work, f"{case}.data")
        with open(data, "w") as f:
            f.write(f"LIGGGHTS data file, generated from state_{case}.csv\n\n{len(state)} atoms\n1 atom types\n\n")
            f.write(f"{-margin!r} {lx + margin!r} xlo xhi\n{-margin!r} {ly + margin!r} ylo yhi\n"
                    f"{-margin!r} {lz + margin!r} zlo zhi\n\nAtoms\n\n")
            for b in state:
                f.write(f"{b['id']} 1 {2 * b['radius']!r} {DENSITY!r} {b['x']!r} {b['y']!r} {b['z']!r}\n")
        at = lines.index("processors      * * *") + 1
        lines.insert(at, f"read_data       {case}.data")
        walls = [("floor", "zplane", 0.0), ("xlo", "xplane", 0.0), ("xhi", "xplane", lx),
                 ("ylo", "yplane", 0.0), ("yhi", "yplane", ly)]
        lines += [f"fix             w{name} all wall/gran {LIGGGHTS_MODEL} primitive type 1 {plane} {pos!r}"
                  for name, plane, pos in walls]
        lines += ["fix             gravity all gravity 9.81 vector 0.0 0.0 -1.0", "fix             integr all nve/sphere",
                  "compute         contacts all contact/atom", "compute         total all reduce sum c_contacts",
                  "thermo_style    custom step atoms c_total", f"thermo          {steps}",
                  "run             1", f"run             {steps - 1}"]
    name = os.path.join(work, f"in.{case}{'_physics' if physics else ''}")
    open(name, "w").write("\n".join(lines) + "\n")
    return name
