# SPDX-License-Identifier: MIT
# SPDX-FileCopyrightText: cordem developers
"""pvpython check of `cordem collide --vtk`: ParaView itself opens the frames and the state file, and finds the rig's
plates, shafts and trestle as surfaces, the spheres with their motion and force arrays, and contact force vectors
whose sum on grain 1 at each frame is minus the sum on grain 2 and equals the body frame's force.

usage: pvpython paraview_check.py RUN_FOLDER
"""
import os
import sys

from paraview import servermanager
from paraview.simple import LoadState, GetSources, PVDReader, XMLMultiBlockDataReader, FindSource
from paraview.vtk.numpy_interface import dataset_adapter as dsa

folder = os.path.abspath(sys.argv[1])
problems = []


def check(ok, message):
    if not ok:
        problems.append(message)


# The frames, read by ParaView's own readers.
walls = XMLMultiBlockDataReader(FileName=os.path.join(folder, "vtk", "walls.vtm"))
walls.UpdatePipeline()
blocks = servermanager.Fetch(walls)
names = [blocks.GetMetaData(i).Get(blocks.NAME()) for i in range(blocks.GetNumberOfBlocks())]
for wall in ("plate_left", "plate_right", "shaft_left", "shaft_right", "trestle"):
    check(wall in names, f"wall {wall} missing from walls.vtm (blocks {names})")
for i, name in enumerate(names):
    block = blocks.GetBlock(i)
    check(block is not None and block.GetNumberOfCells() == 12, f"{name}: {block and block.GetNumberOfCells()} cells, a box has 12")

spheres = PVDReader(FileName=os.path.join(folder, "frames.pvd"))
spheres.UpdatePipelineInformation()
times = list(spheres.TimestepValues)
check(len(times) > 10, f"frames.pvd has {len(times)} frames")
contacts = PVDReader(FileName=os.path.join(folder, "contacts.pvd"))
bodies = PVDReader(FileName=os.path.join(folder, "bodies.pvd"))
touching = 0
for t in times[:: max(1, len(times) // 40)] + times[-1:]:
    spheres.UpdatePipeline(t)
    s = dsa.WrapDataObject(servermanager.Fetch(spheres))
    for array in ("radius", "body_id", "velocity", "angular_velocity", "force"):
        check(array in s.PointData.keys(), f"t = {t}: sphere array {array} missing")
    check(s.GetNumberOfPoints() == 84, f"t = {t}: {s.GetNumberOfPoints()} spheres, two grains of 42 expected")
    contacts.UpdatePipeline(t)
    c = dsa.WrapDataObject(servermanager.Fetch(contacts))
    bodies.UpdatePipeline(t)
    b = dsa.WrapDataObject(servermanager.Fetch(bodies))
    if c.GetNumberOfPoints() == 0:
        continue
    touching += 1
    force = c.PointData["force"].sum(axis=0)
    on_body = b.PointData["force"]
    scale = abs(force).max() + 1e-30
    check(abs(on_body[0] - force).max() < 1e-9 * scale, f"t = {t}: body 1 force {on_body[0]} against contacts {force}")
    check(abs(on_body[0] + on_body[1]).max() < 1e-9 * scale, f"t = {t}: forces on the grains do not balance")
    per_sphere = s.PointData["force"][s.PointData["body_id"] == 2].sum(axis=0)
    check(abs(per_sphere + force).max() < 1e-9 * scale, f"t = {t}: grain 2's sphere forces {per_sphere} against {-force}")
check(touching > 0, "no frame with a contact")

# The state file opens the same files from a folder that is not the current one.
os.chdir("/")
LoadState(os.path.join(folder, "frames.pvsm"), data_directory=folder)
opened = set()
for proxy in GetSources().values():
    if proxy.GetProperty("FileName") is not None:
        file = proxy.GetProperty("FileName").GetData()
        file = file[0] if isinstance(file, list) else file  # a list for the multiblock reader
        name = os.path.relpath(os.path.join(folder, file), folder)
        opened.add(name)
        proxy.UpdatePipeline(times[0])
        # The first frame is before the first contact: only the contacts have no points there.
        check(name == "contacts.pvd" or proxy.GetDataInformation().GetNumberOfPoints() > 0, f"state: {name} read no points")
for reader in ("frames.pvd", "bodies.pvd", "contacts.pvd", os.path.join("vtk", "walls.vtm")):
    check(reader in opened, f"state: no reader of {reader} (it opens {sorted(opened)})")
glyph = FindSource("spheres (radius)")
check(glyph is not None and glyph.GlyphType.GetXMLName() == "SphereSource", "state: spheres are not glyphed as spheres")
check(glyph is not None and list(glyph.ScaleArray) == ["POINTS", "radius"], "state: spheres not scaled by radius")
force = FindSource("contact force")
check(force is not None and list(force.OrientationArray) == ["POINTS", "force"], "state: no contact force arrows")
if force is not None:
    force.UpdatePipeline(times[len(times) // 2])

if problems:
    print("\n".join(problems))
else:
    print(f"ParaView read {len(times)} frames, walls {names}, {touching} sampled frames in contact; the state loads")
sys.stdout.flush()
# Debian's ParaView aborts while tearing down the state's render view where there is no display, after everything
# here has run: leave without the teardown.
os._exit(1 if problems else 0)
