# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
# Runs one peer scenario in Yade from the shared state CSVs written by scenes.py and prints one line
# "RESULT {json}" (run seconds, steps, and for the collisions the kinematic COR and contact duration).
# Usage: yade -n -x -jTHREADS bench/scenarios/yade_scene.py WORK CASE STEPS [physics]
import csv
import json
import math
import os
import sys
import time

from yade import Vector3, Quaternion, utils
from yade.wrapper import *  # noqa: F401,F403 (engines and functors are looked up by name in Yade scripts)

# Yade sets __file__ to its own launcher; argv[0] is this script.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import scenes  # noqa: E402

work, case, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
physics = len(sys.argv) > 4 and sys.argv[4] == "physics"
info = json.load(open(os.path.join(work, "cases.json")))[case]
state = scenes.read_state(os.path.join(work, f"state_{case}.csv"))
bulk = scenes.is_bulk(case)

maize = O.materials.append(FrictMat(young=scenes.YOUNGS_MODULUS, poisson=scenes.POISSON, density=scenes.DENSITY,
                                    frictionAngle=math.atan(scenes.FRICTION)))
# Yade's Hertz-Mindlin turns en into a damping ratio with Thornton et al. (2013) and clips attraction;
# es defaults to en. It has no CDT rolling friction (its moment law is a rotational spring), so mu_r is not set.
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_MindlinPhys(en=scenes.RESTITUTION)],
                    [Law2_ScGeom_MindlinPhys_Mindlin()]),
    NewtonIntegrator(damping=0.0, gravity=(0, 0, -9.81) if bulk else (0, 0, 0)),
]
O.dt = info["time_step"]

tracked = []  # ids whose state.vel is the centroid velocity of a colliding body
member_mass = None
if case == "clumps":
    template = scenes.read_template(os.path.join(work, "template.csv"))[0]
    for b in state:
        q = (b["qw"], b["qx"], b["qy"], b["qz"])
        spheres = []
        for x, y, z, r in template:
            p = scenes.quat_rotate(q, (x, y, z))
            spheres.append(utils.sphere((b["x"] + p[0], b["y"] + p[1], b["z"] + p[2]), r, material=maize))
        # A grid, not the sum of member masses: the grain's spheres overlap heavily.
        clump_id, members = O.bodies.appendClumped(spheres, discretization=20)
        clump = O.bodies[clump_id]
        # Exact mass and principal moments of the union, as cordem and LIGGGHTS use; Yade's body axes are its
        # grid's principal axes, so each takes the exact moment of the template axis it lies along.
        axes = [clump.state.ori * Vector3(*e) for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]
        template_axes = [scenes.quat_rotate(q, e) for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]
        moments = []
        for a in axes:
            k = max(range(3), key=lambda i: abs(a.dot(Vector3(*template_axes[i]))))
            moments.append(info["moments"][k])
        clump.state.mass = info["mass"]
        clump.state.inertia = Vector3(*moments)
        clump.state.vel = Vector3(b["vx"], b["vy"], b["vz"])
        tracked.append(clump_id)
        member_mass = O.bodies[members[0]].state.mass
else:
    tracked = O.bodies.append([utils.sphere((b["x"], b["y"], b["z"]), b["radius"], material=maize) for b in state])
    for i, b in zip(tracked, state):
        O.bodies[i].state.vel = Vector3(b["vx"], b["vy"], b["vz"])
    if bulk:
        lx, ly, _ = info["box"]
        for position, axis in ((0.0, 2), (0.0, 0), (lx, 0), (0.0, 1), (ly, 1)):
            O.bodies.append(utils.wall(position, axis, material=maize))
        tracked = []

result = {"steps": steps}
if physics:
    contact_steps = []

    def watch_contact():
        if O.interactions.countReal() > 0:
            contact_steps.append(O.time)

    O.engines = O.engines + [PyRunner(command="watch_contact()", iterPeriod=1)]
    v0 = [O.bodies[i].state.vel[0] for i in tracked]
    O.run(steps, True)
    v1 = [O.bodies[i].state.vel[0] for i in tracked]
    result["cor_kinematic_centroid"] = -(v1[1] - v1[0]) / (v0[1] - v0[0])
    result["contact_duration_s"] = (contact_steps[-1] - contact_steps[0] + O.dt) if contact_steps else None
    result["omega_after"] = [list(O.bodies[i].state.angVel) for i in tracked]
    result["member_mass_kg"] = member_mass
    result["clump_mass_kg"] = O.bodies[tracked[0]].state.mass
else:
    # As LIGGGHTS' loop time, the timing leaves out the first step (collider set-up) and is scaled to all steps.
    O.run(1, True)
    start = time.perf_counter()
    O.run(steps - 1, True)
    result["run_s"] = (time.perf_counter() - start) * steps / (steps - 1)
    result["contacts"] = O.interactions.countReal()
print("RESULT " + json.dumps(result), flush=True)
