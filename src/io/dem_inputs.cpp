// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "io/dem_inputs.hpp"

#include "core/version.hpp"
#include "io/csv.hpp"

#include <fmt/format.h>

#include <cmath>

namespace cordem::io {

namespace {

std::string num(double v) { return format_double(v); }

// The header every format starts with, behind its comment marker.
std::string provenance(const DemInputs& in, const std::string& marker) {
  std::string out;
  for (const auto& line : in.provenance) out += marker + " " + line + "\n";
  const bool counted = in.grain.name.find("spheres") != std::string::npos;  // the wedge grain's name counts them
  out += fmt::format("{} parameters: {}; grain: {}{}; written by cordem {}\n", marker, in.parameters.source, in.grain.name,
                     counted ? "" : fmt::format(" ({} spheres)", in.grain.radius.size()), kVersion);
  return out;
}

double grain_mass(const DemInputs& in) { return in.parameters.grain.density * in.grain.volume; }
Vec3 grain_moments(const DemInputs& in) { return in.parameters.grain.density * in.grain.principal_inertia_per_density; }

// LIGGGHTS refuses a Young's modulus above 1e9 Pa in SI units unless told the particles are hard.
constexpr double kLiggghtsSoftLimit = 1e9;

}  // namespace

std::string liggghts_input(const DemInputs& in) {
  const Parameters& p = in.parameters;
  const double e_gg = in.grain_cor, e_gp = p.grain_plate.restitution;
  const double mu_gg = p.grain_static_friction, mu_gp = p.grain_plate.static_friction;
  const double mr_gg = p.grain_rolling_friction, mr_gp = p.grain_plate.rolling_friction;
  const Vec3 moments = grain_moments(in);
  std::string out = "# cordem export for LIGGGHTS 3.8 (docs/export.md)\n";
  out += provenance(in, "#");
  out += fmt::format(
      "# Include after create_box with 2 atom types, units si: type 1 = grain ({}), type 2 = plate ({}).\n"
      "# Insert grains with distributiontemplate {} (e.g. fix insert/pack); give plates and walls type 2.\n"
      "# Contact law: Hertz-Mindlin (no slip) with constant directional torque rolling friction, as EDEM; the\n"
      "# dashpot of each element pair is tuned with the clump masses (pair gran with fix multisphere), as EDEM and\n"
      "# cordem's default damping rule do, so the calibrated COR carries over. The plate-plate pair never touches;\n"
      "# it takes the grain-plate values.\n",
      p.grain.name, p.plate.name, kLiggghtsGrainDistribution);
  if (p.grain.youngs_modulus() > kLiggghtsSoftLimit || p.plate.youngs_modulus() > kLiggghtsSoftLimit)
    out += "hard_particles  yes\n";
  out += fmt::format("fix             cordem_m1 all property/global youngsModulus peratomtype {} {}\n",
                     num(p.grain.youngs_modulus()), num(p.plate.youngs_modulus()));
  out += fmt::format("fix             cordem_m2 all property/global poissonsRatio peratomtype {} {}\n",
                     num(p.grain.poisson_ratio), num(p.plate.poisson_ratio));
  const auto pair_matrix = [](double gg, double gp) { return fmt::format("2 {} {} {} {}", num(gg), num(gp), num(gp), num(gp)); };
  out += fmt::format("fix             cordem_m3 all property/global coefficientRestitution peratomtypepair {}\n",
                     pair_matrix(e_gg, e_gp));
  out += fmt::format("fix             cordem_m4 all property/global coefficientFriction peratomtypepair {}\n",
                     pair_matrix(mu_gg, mu_gp));
  out += fmt::format("fix             cordem_m5 all property/global coefficientRollingFriction peratomtypepair {}\n",
                     pair_matrix(mr_gg, mr_gp));
  out += "pair_style      gran model hertz tangential history rolling_friction cdt\n";
  out += "pair_coeff      * *\n";
  out += fmt::format("timestep        {}\n", num(p.simulation.time_step));
  out += "fix             cordem_ms all multisphere\n";
  // The exact mass and principal moments of the union (use_density: no Monte Carlo estimate of either); the spheres
  // are in the principal frame with the origin at the centre of mass, as LIGGGHTS then expects.
  out += fmt::format("fix             cordem_grain all particletemplate/multisphere 15485863 atom_type 1 density "
                     "constant {} nspheres {} ntry 1000000 spheres &\n",
                     num(p.grain.density), in.grain.radius.size());
  for (std::size_t i = 0; i < in.grain.radius.size(); ++i) {
    const Vec3& c = in.grain.local_center[i];
    out += fmt::format("                {} {} {} {} &\n", num(c.x()), num(c.y()), num(c.z()), num(in.grain.radius[i]));
  }
  out += fmt::format("                type 1 mass {} use_density inertia_tensor {} 0 0 {} 0 {}\n",
                     num(grain_mass(in)), num(moments.x()), num(moments.y()), num(moments.z()));
  out += fmt::format("fix             {} all particledistribution/discrete 32452843 1 cordem_grain 1.0\n",
                     kLiggghtsGrainDistribution);
  return out;
}

std::string yade_input(const DemInputs& in) {
  const Parameters& p = in.parameters;
  const Vec3 moments = grain_moments(in);
  std::string out = "# cordem export for Yade (docs/export.md): run inside yade, e.g. exec(open('this.py').read())\n";
  out += provenance(in, "#");
  out += "#\n"
         "# Caution: Yade's Hertz-Mindlin (Ip2_FrictMat_FrictMat_MindlinPhys) damps each element pair with the two member\n"
         "# spheres' own masses, EDEM and LIGGGHTS with the clump masses (docs/collision-test.md, 'Damping of clump\n"
         "# contacts'). With the same en a Yade clump collision is less damped, so the calibrated COR is not Yade's\n"
         "# input: calibrate for Yade with `cordem calibrate --model dem:damping=element`. Yade has no constant\n"
         "# directional torque rolling friction: the rolling friction coefficients are listed, not applied.\n";
  out += "import math\n"
         "from yade import Vector3, Quaternion, utils\n"
         "from yade.wrapper import *  # noqa: F401,F403\n\n";
  const auto material = [&](const body::Material& m, double friction) {
    return fmt::format("FrictMat(young={}, poisson={}, density={}, frictionAngle=math.atan({}), label='{}')",
                       num(m.youngs_modulus()), num(m.poisson_ratio), num(m.density), num(friction), m.name);
  };
  out += fmt::format("grain_material = O.materials.append({})\n", material(p.grain, p.grain_static_friction));
  out += fmt::format("plate_material = O.materials.append({})\n", material(p.plate, p.grain_plate.static_friction));
  out += fmt::format("GRAIN_GRAIN_RESTITUTION = {}\nGRAIN_PLATE_RESTITUTION = {}\n", num(in.grain_cor),
                     num(p.grain_plate.restitution));
  out += fmt::format("GRAIN_GRAIN_ROLLING_FRICTION = {}  # not applied (above)\nGRAIN_PLATE_ROLLING_FRICTION = {}  # not applied\n",
                     num(p.grain_rolling_friction), num(p.grain_plate.rolling_friction));
  out += fmt::format("O.dt = {}\n\n", num(p.simulation.time_step));
  out += "# The pair values by material id; Yade's default (the smaller friction angle) would give the grain-grain pair\n"
         "# the grain-plate friction when that is smaller.\n"
         "O.engines = [\n"
         "    ForceResetter(),\n"
         "    InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb(), Bo1_Wall_Aabb()]),\n"
         "    InteractionLoop(\n"
         "        [Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],\n"
         "        [Ip2_FrictMat_FrictMat_MindlinPhys(\n"
         "            en=MatchMaker(matches=((grain_material, grain_material, GRAIN_GRAIN_RESTITUTION),\n"
         "                                   (grain_material, plate_material, GRAIN_PLATE_RESTITUTION))),\n"
         "            frictAngle=MatchMaker(matches=(\n";
  out += fmt::format("                (grain_material, grain_material, math.atan({})),\n"
                     "                (grain_material, plate_material, math.atan({})))))],\n",
                     num(p.grain_static_friction), num(p.grain_plate.static_friction));
  out += "        [Law2_ScGeom_MindlinPhys_Mindlin()]),\n"
         "    NewtonIntegrator(damping=0.0, gravity=(0, 0, -9.81)),  # Yade's default numerical damping is 0.2\n"
         "]\n\n";
  out += "# The grain: (centre, radius) in its principal frame, origin at the centre of mass, metres.\n"
         "GRAIN_SPHERES = [\n";
  for (std::size_t i = 0; i < in.grain.radius.size(); ++i) {
    const Vec3& c = in.grain.local_center[i];
    out += fmt::format("    (Vector3({}, {}, {}), {}),\n", num(c.x()), num(c.y()), num(c.z()), num(in.grain.radius[i]));
  }
  out += "]\n";
  out += fmt::format("GRAIN_MASS = {}  # kg, density x volume of the union of the spheres\n", num(grain_mass(in)));
  out += fmt::format("GRAIN_MOMENTS = ({}, {}, {})  # kg m^2, about the principal axes x, y, z above\n\n",
                     num(moments.x()), num(moments.y()), num(moments.z()));
  out += "def add_grain(position, orientation=Quaternion((1, 0, 0), 0), velocity=Vector3(0, 0, 0),\n"
         "              angular_velocity=Vector3(0, 0, 0)):\n"
         "    \"\"\"Adds one grain (a clump) with its principal frame turned by orientation; returns the clump id.\"\"\"\n"
         "    spheres = [utils.sphere(Vector3(*position) + orientation * c, r, material=grain_material)\n"
         "               for c, r in GRAIN_SPHERES]\n"
         "    clump_id, _ = O.bodies.appendClumped(spheres, discretization=20)\n"
         "    clump = O.bodies[clump_id]\n"
         "    # Yade's clump axes come from its grid integration: each takes the exact moment of the grain axis it lies along.\n"
         "    axes = [orientation * Vector3(*e) for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]\n"
         "    moments = []\n"
         "    for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1)):\n"
         "        a = clump.state.ori * Vector3(*e)\n"
         "        moments.append(GRAIN_MOMENTS[max(range(3), key=lambda k: abs(a.dot(axes[k])))])\n"
         "    clump.state.mass = GRAIN_MASS\n"
         "    clump.state.inertia = Vector3(*moments)\n"
         "    clump.state.vel = Vector3(*velocity)\n"
         "    clump.state.angVel = Vector3(*angular_velocity)\n"
         "    return clump_id\n";
  return out;
}

std::string edem_table(const DemInputs& in) {
  const Parameters& p = in.parameters;
  const Vec3 moments = grain_moments(in);
  std::string out = "# cordem export for EDEM (docs/export.md): the values to type into EDEM Creator\n";
  out += provenance(in, "#");
  out += "section,item,property,value,unit\n";
  const auto row = [&](const std::string& section, const std::string& item, const std::string& property, double value,
                       const std::string& unit) { out += csv_line({section, item, property, num(value), unit}); };
  const auto text_row = [&](const std::string& section, const std::string& item, const std::string& property,
                            const std::string& value) { out += csv_line({section, item, property, value, ""}); };
  for (const body::Material* m : {&p.grain, &p.plate}) {
    row("Bulk Material", m->name, "Poisson's Ratio", m->poisson_ratio, "");
    row("Bulk Material", m->name, "Shear Modulus", m->shear_modulus, "Pa");
    row("Bulk Material", m->name, "Density", m->density, "kg/m3");
  }
  const std::string gg = p.grain.name + " / " + p.grain.name, gp = p.grain.name + " / " + p.plate.name;
  row("Interaction", gg, "Coefficient of Restitution", in.grain_cor, "");
  row("Interaction", gg, "Coefficient of Static Friction", p.grain_static_friction, "");
  row("Interaction", gg, "Coefficient of Rolling Friction", p.grain_rolling_friction, "");
  row("Interaction", gp, "Coefficient of Restitution", p.grain_plate.restitution, "");
  row("Interaction", gp, "Coefficient of Static Friction", p.grain_plate.static_friction, "");
  row("Interaction", gp, "Coefficient of Rolling Friction", p.grain_plate.rolling_friction, "");
  text_row("Physics", "Particle to Particle", "Base model", "Hertz-Mindlin (no slip)");
  text_row("Physics", "Particle to Particle", "Rolling Friction", "Standard Rolling Friction");
  text_row("Physics", "Particle to Geometry", "Base model", "Hertz-Mindlin (no slip)");
  text_row("Physics", "Particle to Geometry", "Rolling Friction", "Standard Rolling Friction");
  row("Simulator", "Time Step", "Fixed Time Step", p.simulation.time_step, "s");
  const double rayleigh = body::rayleigh_time_step(in.grain.min_radius(), p.grain);
  row("Simulator", "Time Step", "Rayleigh Time Step", rayleigh, "s");
  row("Simulator", "Time Step", "Fixed Time Step (percent of Rayleigh)", 100.0 * p.simulation.time_step / rayleigh, "%");
  const std::string particle = in.grain.name;
  row("Particle", particle, "Spheres", static_cast<double>(in.grain.radius.size()), "");
  row("Particle", particle, "Volume", in.grain.volume * 1e9, "mm3");
  row("Particle", particle, "Mass", grain_mass(in), "kg");
  row("Particle", particle, "Moment of Inertia X", moments.x(), "kg m2");
  row("Particle", particle, "Moment of Inertia Y", moments.y(), "kg m2");
  row("Particle", particle, "Moment of Inertia Z", moments.z(), "kg m2");
  return out;
}

std::string edem_spheres_csv(const DemInputs& in) {
  // One sphere surface per row, centre and radius in mm (the unit chosen at import); not checked against EDEM itself.
  std::string out = "X (mm),Y (mm),Z (mm),Radius (mm)\n";
  for (std::size_t i = 0; i < in.grain.radius.size(); ++i) {
    const Vec3 c = 1e3 * in.grain.local_center[i];
    out += csv_line({num(c.x()), num(c.y()), num(c.z()), num(1e3 * in.grain.radius[i])});
  }
  return out;
}

}  // namespace cordem::io
