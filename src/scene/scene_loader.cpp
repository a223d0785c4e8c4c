// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// TOML scene -> World: materials, interactions, templates, bodies, walls, time step, output (docs/scene-format.md).
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "geometry/clump_template.hpp"
#include "io/checkpoint.hpp"
#include "io/stl.hpp"
#include "io/template_csv.hpp"
#include "scene/scene.hpp"
#include "scene/toml_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>

namespace cordem::scene {

namespace {

using integrate::World;

struct Context {
  std::string file;
  std::filesystem::path base_dir;
};

body::Material read_material(const TomlReader& r, const std::string& name) {
  body::Material m;
  m.name = name;
  m.density = r.number("density");
  if (m.density <= 0) r.fail_at(*r.node("density"), "density", "must be positive");
  m.poisson_ratio = r.number("poisson_ratio");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    r.fail_at(*r.node("poisson_ratio"), "poisson_ratio", "must lie in (-1, 0.5)");
  const bool has_g = r.has("shear_modulus"), has_e = r.has("youngs_modulus");
  if (has_g == has_e) r.fail("shear_modulus", "give exactly one of shear_modulus and youngs_modulus");
  if (has_g) {
    m.shear_modulus = r.number("shear_modulus");
    if (m.shear_modulus <= 0) r.fail_at(*r.node("shear_modulus"), "shear_modulus", "must be positive");
  } else {
    const double e = r.number("youngs_modulus");
    if (e <= 0) r.fail_at(*r.node("youngs_modulus"), "youngs_modulus", "must be positive");
    m.shear_modulus = e / (2.0 * (1.0 + m.poisson_ratio));  // G = E / (2 (1 + nu))
  }
  r.reject_unknown_keys();
  return m;
}

body::Interaction read_interaction(const TomlReader& r) {
  body::Interaction in;
  in.restitution = r.number("restitution");
  if (in.restitution < 0 || in.restitution > 1) r.fail_at(*r.node("restitution"), "restitution", "must lie in [0, 1]");
  in.static_friction = r.number("static_friction");
  if (in.static_friction < 0) r.fail_at(*r.node("static_friction"), "static_friction", "must not be negative");
  in.rolling_friction = r.number("rolling_friction", 0.0);
  if (in.rolling_friction < 0) r.fail_at(*r.node("rolling_friction"), "rolling_friction", "must not be negative");
  return in;
}

template <class E>
E parse_enum(const TomlReader& r, const std::string& key, E fallback, std::optional<E> (*parse)(std::string_view),
             const char* allowed) {
  if (!r.has(key)) {
    r.node(key);
    return fallback;
  }
  const std::string s = r.string(key);
  if (auto v = parse(s)) return *v;
  r.fail_at(*r.node(key), key, fmt::format("unknown value '{}' (allowed: {})", s, allowed));
}

contact::ContactOptions read_contact_options(const TomlReader& r, contact::ClumpIntegrator& integrator) {
  const std::string preset = r.string("preset", "edem");
  contact::ContactOptions o;
  if (preset == "liggghts") o = contact::ContactOptions::liggghts();
  else if (preset != "edem") r.fail_at(*r.node("preset"), "preset", "unknown value (allowed: edem, liggghts)");
  o.coulomb_limit = parse_enum(r, "coulomb_limit", o.coulomb_limit, contact::parse_coulomb_limit, "elastic, total");
  o.clip_attractive = r.boolean("clip_attractive", o.clip_attractive);
  o.history_update = parse_enum(r, "history_update", o.history_update, contact::parse_history_update,
                                "project_then_add, add_then_project, rotate_then_add");
  o.tangential_damping = r.boolean("tangential_damping", o.tangential_damping);
  o.rolling = parse_enum(r, "rolling", o.rolling, contact::parse_rolling_model, "none, edem_cdt, liggghts_cdt");
  o.rolling_lever = parse_enum(r, "rolling_lever", o.rolling_lever, contact::parse_rolling_lever,
                               "com_distance, sphere_radius");
  o.rolling_force = parse_enum(r, "rolling_force", o.rolling_force, contact::parse_rolling_force, "total, elastic");
  o.rolling_tangent_projection = r.boolean("rolling_tangent_projection", o.rolling_tangent_projection);
  // effective_mass is the key's first spelling (body = edem, sphere_share), kept so older scenes still load.
  if (r.has("effective_mass") && r.has("damping_mass"))
    r.fail_at(*r.node("effective_mass"), "effective_mass", "give damping_mass or effective_mass, not both");
  if (r.has("effective_mass")) {
    const std::string mass = r.string("effective_mass");
    if (mass == "body") o.damping_mass = contact::DampingMass::edem;
    else if (mass == "sphere_share") o.damping_mass = contact::DampingMass::sphere_share;
    else r.fail_at(*r.node("effective_mass"), "effective_mass", "unknown value (allowed: body, sphere_share)");
  } else {
    r.node("effective_mass");
  }
  o.damping_mass = parse_enum(r, "damping_mass", o.damping_mass, contact::parse_damping_mass, contact::kDampingMassNames);
  integrator = parse_enum(r, "clump_integrator", integrator, contact::parse_clump_integrator, "no_squish, richardson");
  r.reject_unknown_keys();
  return o;
}

std::filesystem::path resolve(const Context& ctx, const std::string& p) {
  std::filesystem::path path(p);
  return path.is_absolute() ? path : ctx.base_dir / path;
}

body::Shape read_template(const TomlReader& r, const std::string& name, const Context& ctx) {
  std::vector<Vec3> centers;
  std::vector<double> radii;
  const bool has_spheres = r.has("spheres"), has_csv = r.has("csv");
  if (has_spheres == has_csv) r.fail("spheres", "give exactly one of spheres (inline [x,y,z,r] list) and csv");
  const double unit = r.number("length_unit", 1.0);
  if (unit <= 0) r.fail_at(*r.node("length_unit"), "length_unit", "must be positive");
  if (has_spheres) {
    const toml::array* arr = r.array("spheres");
    for (const toml::node& e : *arr) {
      const toml::array* s = e.as_array();
      if (!s || s->size() != 4) r.fail_at(e, "spheres", "each sphere is [x, y, z, r]");
      double v[4];
      for (std::size_t k = 0; k < 4; ++k) {
        const toml::node& c = *s->get(k);
        if (!c.is_number()) r.fail_at(c, "spheres", "expected numbers");
        v[k] = c.value<double>().value() * unit;
        if (!std::isfinite(v[k])) r.fail_at(c, "spheres", "must be finite");
      }
      if (v[3] <= 0) r.fail_at(e, "spheres", "radius must be positive");
      centers.emplace_back(v[0], v[1], v[2]);
      radii.push_back(v[3]);
    }
    if (centers.empty()) r.fail_at(*r.node("spheres"), "spheres", "no spheres");
  } else {
    const auto spheres = io::read_template_csv(resolve(ctx, r.string("csv")), unit);
    centers = spheres.centers;
    radii = spheres.radii;
  }
  r.reject_unknown_keys();
  try {
    return geometry::make_clump_template(name, centers, radii);
  } catch (const std::invalid_argument& e) {
    r.fail(has_csv ? "csv" : "spheres", e.what());
  }
}

Quat read_orientation(const TomlReader& r) {
  if (r.has("orientation") && r.has("axis_angle_deg")) r.fail("orientation", "give orientation or axis_angle_deg, not both");
  if (r.has("orientation")) {
    const auto q = r.numbers("orientation");
    if (q.size() != 4) r.fail_at(*r.node("orientation"), "orientation", "expected a quaternion [w, x, y, z]");
    const Quat quat(q[0], q[1], q[2], q[3]);
    if (quat.norm() < 1e-12) r.fail_at(*r.node("orientation"), "orientation", "quaternion has zero length");
    return quat.normalized();
  }
  if (r.has("axis_angle_deg")) {
    const auto a = r.numbers("axis_angle_deg");
    if (a.size() != 4) r.fail_at(*r.node("axis_angle_deg"), "axis_angle_deg", "expected [ax, ay, az, angle_deg]");
    const Vec3 axis(a[0], a[1], a[2]);
    if (axis.norm() < 1e-12) r.fail_at(*r.node("axis_angle_deg"), "axis_angle_deg", "axis has zero length");
    return Quat(Eigen::AngleAxisd(a[3] * kPi / 180.0, axis.normalized()));
  }
  r.node("orientation");
  r.node("axis_angle_deg");
  return Quat::Identity();
}

Vec3 unit_vector(const TomlReader& r, const std::string& key) {
  const Vec3 v = r.vec3(key);
  if (v.norm() < 1e-12) r.fail_at(*r.node(key), key, "vector has zero length");
  return v.normalized();
}

/// Largest distance a body's sphere centre may travel in one time step, as a fraction of the body's smallest
/// sphere radius R. Why 1 %: a Hertz impact at normal speed v lasts t_c = 2.94 delta_max / v (Johnson 1985,
/// §11.4), so it gets N = t_c / dt = 2.94 (delta_max / R) / (v dt / R) steps. Hertz's small-strain law holds
/// to delta_max of about 0.1 R at the most, and a contact resolved by the usual fraction of the Rayleigh step
/// takes a few tens of steps: N >= 30 at delta_max = 0.1 R needs v dt <= 2.94 * 0.1 / 30 R, about 0.01 R. A
/// faster body is under-resolved whatever its material (a stiffer one, with a smaller delta_max, even more),
/// and at v dt >= 2 R a sphere can pass through another without any step seeing the overlap.
constexpr double kMaxStepTravelFraction = 0.01;

// A body fast enough to cross a sizeable part of its smallest sphere in one step cannot have its contacts resolved
// (kMaxStepTravelFraction says why): refused rather than run to a silently wrong result. A sphere centre moves
// at most (|v| + |omega| rho_max) dt in a step, rho_max the largest distance of a sphere centre from the centre of mass.
void check_step_travel(const TomlReader& r, const body::Shape& shape, const Vec3& v, const Vec3& w, double dt) {
  const double radius = shape.min_radius();
  double rho_max = 0;
  for (const Vec3& c : shape.local_center) rho_max = std::max(rho_max, c.norm());
  const double limit = kMaxStepTravelFraction * radius;
  const double by_translation = v.norm() * dt, by_rotation = w.norm() * rho_max * dt;
  if (by_translation + by_rotation <= limit) return;
  const std::string why = fmt::format(
      "a Hertz contact needs tens of steps, so no sphere may travel more than {:g} % of the body's smallest sphere "
      "radius ({:g} m) in one step; lower the speed or the time step",
      100 * kMaxStepTravelFraction, radius);
  if (by_rotation <= 0.5 * limit || by_translation > by_rotation) {
    const double allowed = std::max(0.0, limit - by_rotation) / dt;
    r.fail_at(*r.node("velocity"), "velocity",
              fmt::format("{:g} m/s moves the body {:g} m in a time step of {:g} s{}, above the limit of {:g} m "
                          "({:g} m/s at this step): {}",
                          v.norm(), by_translation, dt,
                          by_rotation > 0 ? fmt::format(" (its spin adds {:g} m)", by_rotation) : std::string(),
                          limit, allowed, why));
  }
  const double allowed = std::max(0.0, limit - by_translation) / (rho_max * dt);
  r.fail_at(*r.node("angular_velocity"), "angular_velocity",
            fmt::format("{:g} rad/s turns the body's outermost sphere centre ({:g} m from the centre of mass) by {:g} m "
                        "in a time step of {:g} s{}, above the limit of {:g} m ({:g} rad/s at this step): {}",
                        w.norm(), rho_max, by_rotation, dt,
                        by_translation > 0 ? fmt::format(" (its translation adds {:g} m)", by_translation) : std::string(),
                        limit, allowed, why));
}

void read_walls(const toml::array& arr, const std::map<std::string, body::MaterialId>& material_ids, World& world,
                const Context& ctx) {
  std::size_t index = 0;
  for (const toml::node& n : arr) {
    const std::string prefix = fmt::format("walls.{}", index++);
    const toml::table* t = n.as_table();
    if (!t) throw InputError(ctx.file, static_cast<long>(n.source().begin.line), prefix, "expected a table");
    TomlReader r(*t, prefix, ctx.file);
    body::Wall wall;
    wall.name = r.string("name", prefix);
    const std::string mat = r.string("material");
    const auto it = material_ids.find(mat);
    if (it == material_ids.end()) r.fail_at(*r.node("material"), "material", fmt::format("unknown material '{}'", mat));
    wall.material = it->second;
    const std::string type = r.string("type");
    if (type == "plane") {
      body::PlaneWall p;
      p.point = r.vec3("point");
      p.normal = unit_vector(r, "normal");
      wall.geometry = p;
      world.add_wall(wall);
    } else if (type == "rectangle") {
      body::RectangleWall rect;
      rect.center = r.vec3("center");
      rect.normal = unit_vector(r, "normal");
      Vec3 u = unit_vector(r, "axis_u");
      u = u - u.dot(rect.normal) * rect.normal;
      if (u.norm() < 1e-9) r.fail_at(*r.node("axis_u"), "axis_u", "must not be parallel to the normal");
      rect.axis_u = u.normalized();
      rect.axis_v = rect.normal.cross(rect.axis_u);
      const auto size = r.numbers("size");
      if (size.size() != 2 || size[0] <= 0 || size[1] <= 0)
        r.fail_at(*r.node("size"), "size", "expected two positive lengths [along axis_u, across]");
      rect.half_u = 0.5 * size[0];
      rect.half_v = 0.5 * size[1];
      rect.two_sided = r.boolean("two_sided", true);
      wall.geometry = rect;
      world.add_wall(wall);
    } else if (type == "box" || type == "container") {
      const Vec3 center = r.vec3("center");
      const Vec3 size = r.vec3("size");
      if ((size.array() <= 0).any()) r.fail_at(*r.node("size"), "size", "lengths must be positive");
      const Quat q = read_orientation(r);
      if (type == "box") {
        body::SolidBoxWall b;
        b.center = center;
        b.orientation = q;
        b.half_size = 0.5 * size;
        wall.geometry = b;
        world.add_wall(wall);
      } else {
        // A container is six inward-facing one-sided rectangles; open_top drops the +z face.
        const bool open_top = r.boolean("open_top", false);
        const Vec3 h = 0.5 * size;
        for (int axis = 0; axis < 3; ++axis) {
          for (int sign : {-1, 1}) {
            if (open_top && axis == 2 && sign == 1) continue;
            body::RectangleWall rect;
            Vec3 local_n = Vec3::Zero();
            local_n[axis] = -sign;  // inward
            Vec3 offset = Vec3::Zero();
            offset[axis] = sign * h[axis];
            const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
            rect.center = center + q * offset;
            rect.normal = q * local_n;
            rect.axis_u = q * Vec3::Unit(ua);
            rect.axis_v = rect.normal.cross(rect.axis_u);
            rect.half_u = h[ua];
            rect.half_v = h[va];
            rect.two_sided = false;
            body::Wall face = wall;
            face.name = fmt::format("{}.{}{}", wall.name, sign > 0 ? '+' : '-', "xyz"[axis]);
            face.geometry = rect;
            world.add_wall(face);
          }
        }
      }
    } else if (type == "mesh") {
      const std::filesystem::path file = resolve(ctx, r.string("file"));
      const double unit = r.number("length_unit", 1.0);
      if (unit <= 0) r.fail_at(*r.node("length_unit"), "length_unit", "must be positive (metres per file unit)");
      const Vec3 translate = r.vec3("translate", Vec3::Zero());
      geometry::TriangleMesh mesh = io::read_stl(file, unit);
      for (Vec3& v : mesh.vertices) v += translate;
      body::MeshWall m;
      m.mesh = std::make_shared<const geometry::TriangleMesh>(std::move(mesh));
      m.source = file.string();
      wall.geometry = m;
      world.add_wall(wall);
    } else {
      r.fail_at(*r.node("type"), "type", fmt::format("unknown wall type '{}' (allowed: plane, rectangle, box, container, mesh)", type));
    }
    r.reject_unknown_keys();
  }
}

OutputConfig read_output(const TomlReader& r) {
  OutputConfig o;
  const auto positive = [&](const std::string& key, double fallback) {
    const double v = r.number(key, fallback);
    if (!(v > 0)) r.fail_at(*r.node(key), key, "must be positive");
    return v;
  };
  o.interval = positive("interval", o.interval);
  o.high_rate_interval = positive("high_rate_interval", o.high_rate_interval);
  const std::string trig = r.string("trigger", "proximity");
  if (trig == "proximity") o.trigger = SampleTrigger::proximity;
  else if (trig == "always") o.trigger = SampleTrigger::always;
  else if (trig == "never") o.trigger = SampleTrigger::never;
  else r.fail_at(*r.node("trigger"), "trigger", "unknown value (allowed: proximity, always, never)");
  o.trigger_margin = r.number("trigger_margin", o.trigger_margin);
  if (o.trigger_margin < 0) r.fail_at(*r.node("trigger_margin"), "trigger_margin", "must not be negative");
  o.trigger_after = r.number("trigger_after", o.trigger_after);
  if (o.trigger_after < 0) r.fail_at(*r.node("trigger_after"), "trigger_after", "must not be negative");
  if (const toml::array* ids = r.array("trigger_bodies")) {
    for (const toml::node& n : *ids) {
      if (!n.is_integer()) r.fail_at(n, "trigger_bodies", "expected body ids (integers)");
      o.trigger_bodies.push_back(*n.value<std::int64_t>());
    }
  }
  o.bodies = r.boolean("bodies", o.bodies);
  o.contacts = r.boolean("contacts", o.contacts);
  o.vtk = r.boolean("vtk", o.vtk);
  o.vtk_interval = positive("vtk_interval", o.vtk_interval);
  if (r.has("checkpoint_times")) o.checkpoint_times = r.numbers("checkpoint_times");
  o.final_checkpoint = r.boolean("final_checkpoint", o.final_checkpoint);
  r.reject_unknown_keys();
  return o;
}

Scene build_scene(toml::table& doc, const Context& ctx) {
  Scene scene;
  scene.source = ctx.file;
  TomlReader root(doc, "", ctx.file);

  // Materials.
  const toml::table* mats = root.table("materials");
  if (!mats || mats->empty()) root.fail("materials", "at least one material is required");
  std::vector<body::Material> materials;
  std::map<std::string, body::MaterialId> material_ids;
  for (const auto& [k, v] : *mats) {
    const std::string name(k.str());
    if (!v.is_table()) root.fail_at(v, "materials." + name, "expected a table");
    material_ids[name] = static_cast<body::MaterialId>(materials.size());
    materials.push_back(read_material(TomlReader(*v.as_table(), "materials." + name, ctx.file), name));
  }

  // Interactions: [[interactions]] materials = ["a", "b"].
  body::PairTable pairs(materials.size());
  if (const toml::array* inter = root.array("interactions")) {
    std::size_t index = 0;
    for (const toml::node& n : *inter) {
      const std::string prefix = fmt::format("interactions.{}", index++);
      const toml::table* t = n.as_table();
      if (!t) throw InputError(ctx.file, static_cast<long>(n.source().begin.line), prefix, "expected a table");
      TomlReader r(*t, prefix, ctx.file);
      const toml::array* names = r.array("materials");
      if (!names || names->size() != 2) r.fail("materials", "expected two material names");
      body::MaterialId ids[2];
      for (std::size_t k = 0; k < 2; ++k) {
        const auto s = names->get(k)->value<std::string>();
        if (!s || !material_ids.count(*s)) r.fail_at(*names->get(k), "materials", "unknown material");
        ids[k] = material_ids[*s];
      }
      if (pairs.defined(ids[0], ids[1])) r.fail_at(n, "materials", "interaction defined twice");
      const body::Interaction in = read_interaction(r);
      r.reject_unknown_keys();
      pairs.set(ids[0], ids[1], body::make_pair_params(materials[ids[0]], materials[ids[1]], in));
    }
  }

  // Templates.
  std::vector<body::Shape> shapes;
  std::map<std::string, body::TemplateId> template_ids;
  if (const toml::table* tpls = root.table("templates")) {
    for (const auto& [k, v] : *tpls) {
      const std::string name(k.str());
      if (!v.is_table()) root.fail_at(v, "templates." + name, "expected a table");
      template_ids[name] = static_cast<body::TemplateId>(shapes.size());
      shapes.push_back(read_template(TomlReader(*v.as_table(), "templates." + name, ctx.file), name, ctx));
    }
  }

  // Simulation settings (time step is resolved after bodies are known).
  const toml::table* sim_table = root.table("simulation");
  if (!sim_table) root.fail("simulation", "missing [simulation] table");
  TomlReader sim(*sim_table, "simulation", ctx.file);
  integrate::WorldConfig config;
  config.gravity = sim.vec3("gravity", Vec3(0, 0, -9.81));
  const std::int64_t threads = sim.integer("threads", 1);
  if (threads < 1 || threads > 4096) sim.fail_at(*sim.node("threads"), "threads", "must be from 1 to 4096");
  config.threads = static_cast<int>(threads);
  config.fast_forward = sim.boolean("fast_forward", true);
  config.exact_free_flight = sim.boolean("exact_free_flight", true);
  config.track_energy = sim.boolean("energy_budget", false);
  // A scene run reads the contacts at its output samples only (the recorder, the frames).
  config.contact_results_on_request = true;
  config.cell_size = sim.number("cell_size", 0.0);
  if (config.cell_size < 0) sim.fail_at(*sim.node("cell_size"), "cell_size", "must not be negative");
  scene.duration = sim.number("duration");
  if (!(scene.duration > 0)) sim.fail_at(*sim.node("duration"), "duration", "must be positive");
  if (const toml::table* c = root.table("contact")) {
    config.contact = read_contact_options(TomlReader(*c, "contact", ctx.file), config.clump_integrator);
  }

  // Bodies: each either a template or a single sphere (radius).
  struct PendingBody {
    body::TemplateId shape;
    body::MaterialId material;
    Vec3 x, v, w;
    Quat q;
    std::int64_t id;
    bool fixed;
    const toml::table* table;  // for messages naming the body's keys
    std::string prefix;
  };
  std::vector<PendingBody> pending;
  std::map<double, body::TemplateId> sphere_templates;
  const toml::array* body_arr = root.array("bodies");
  if (!body_arr || body_arr->empty()) root.fail("bodies", "at least one body is required");
  std::set<std::int64_t> seen_ids;
  std::size_t index = 0;
  for (const toml::node& n : *body_arr) {
    const std::string prefix = fmt::format("bodies.{}", index);
    const toml::table* t = n.as_table();
    if (!t) throw InputError(ctx.file, static_cast<long>(n.source().begin.line), prefix, "expected a table");
    TomlReader r(*t, prefix, ctx.file);
    PendingBody b;
    b.table = t;
    b.prefix = prefix;
    b.id = r.integer("id", static_cast<std::int64_t>(index));
    if (!seen_ids.insert(b.id).second) r.fail_at(n, "id", fmt::format("duplicate body id {}", b.id));
    const std::string mat = r.string("material");
    if (!material_ids.count(mat)) r.fail_at(*r.node("material"), "material", fmt::format("unknown material '{}'", mat));
    b.material = material_ids[mat];
    const bool has_tpl = r.has("template"), has_radius = r.has("radius");
    if (has_tpl == has_radius) r.fail("template", "give exactly one of template and radius");
    Quat input_to_space = read_orientation(r);
    if (has_tpl) {
      const std::string name = r.string("template");
      if (!template_ids.count(name)) r.fail_at(*r.node("template"), "template", fmt::format("unknown template '{}'", name));
      b.shape = template_ids[name];
    } else {
      const double radius = r.number("radius");
      if (!(radius > 0)) r.fail_at(*r.node("radius"), "radius", "must be positive");
      if (!sphere_templates.count(radius)) {
        const Vec3 c = Vec3::Zero();
        sphere_templates[radius] = static_cast<body::TemplateId>(shapes.size());
        try {
          shapes.push_back(
              geometry::make_clump_template(fmt::format("sphere:{}", radius), std::span(&c, 1), std::span(&radius, 1)));
        } catch (const std::invalid_argument& e) {
          r.fail_at(*r.node("radius"), "radius", e.what());
        }
      }
      b.shape = sphere_templates[radius];
    }
    // The user orients the shape as described in its file; the body frame is the principal frame.
    b.q = (input_to_space * shapes[b.shape].principal_to_input).normalized();
    b.x = r.vec3("position");
    b.v = r.vec3("velocity", Vec3::Zero());
    b.w = r.vec3("angular_velocity", Vec3::Zero());
    b.fixed = r.boolean("fixed", false);
    r.reject_unknown_keys();
    pending.push_back(b);
    ++index;
  }
  for (std::size_t i = 0; i < pending.size(); ++i)
    for (std::size_t j = i; j < pending.size(); ++j)
      if (!pairs.defined(pending[i].material, pending[j].material))
        root.fail("interactions", fmt::format("no interaction for materials '{}' and '{}'",
                                              materials[pending[i].material].name, materials[pending[j].material].name));

  // Rayleigh step of the smallest particle sphere over particle materials (walls are not particles, spec §2.8).
  double rayleigh = std::numeric_limits<double>::infinity();
  for (const auto& b : pending)
    rayleigh = std::min(rayleigh, body::rayleigh_time_step(shapes[b.shape].min_radius(), materials[b.material]));
  scene.rayleigh_time_step = rayleigh;
  const bool has_dt = sim.has("time_step"), has_frac = sim.has("time_step_fraction");
  if (has_dt == has_frac) sim.fail("time_step", "give exactly one of time_step and time_step_fraction (of the Rayleigh step)");
  if (has_dt) {
    config.time_step = sim.number("time_step");
    if (!(config.time_step > 0)) sim.fail_at(*sim.node("time_step"), "time_step", "must be positive");
    if (config.time_step > rayleigh)
      sim.fail_at(*sim.node("time_step"), "time_step",
                  fmt::format("{} s is above the Rayleigh time step {} s of the smallest sphere", config.time_step, rayleigh));
  } else {
    const double f = sim.number("time_step_fraction");
    if (!(f > 0 && f <= 1)) sim.fail_at(*sim.node("time_step_fraction"), "time_step_fraction", "must lie in (0, 1]");
    config.time_step = f * rayleigh;
  }
  // A step far below anything a DEM user would pick makes a run that never ends: refused, not hung.
  constexpr double kMaxSteps = 1e10;
  if (const double steps = scene.duration / config.time_step; steps > kMaxSteps) {
    const std::string key = has_dt ? "time_step" : "time_step_fraction";
    sim.fail_at(*sim.node(key), key,
                fmt::format("a duration of {:g} s in steps of {:g} s is {:.3g} steps, more than {:g}: the run would "
                            "not finish (check the step and the duration)",
                            scene.duration, config.time_step, steps, kMaxSteps));
  }
  sim.reject_unknown_keys();
  for (const auto& b : pending) {
    // A template of spheres beyond ~1e60 m has moments of inertia that overflow, and the body would run on NaN.
    const body::Shape& shape = shapes[b.shape];
    const double density = materials[b.material].density;
    const double mass = density * shape.volume;
    const Vec3 inertia = density * shape.principal_inertia_per_density;
    if (!std::isfinite(mass) || !(mass > 0) || !inertia.allFinite() || !std::isfinite(shape.bounding_radius))
      TomlReader(*b.table, b.prefix, ctx.file)
          .fail(b.table->contains("radius") ? "radius" : "template", fmt::format("a body of mass {:g} kg with principal moments of inertia ({:g}, {:g}, {:g}) "
                                        "kg m^2 and bounding radius {:g} m is beyond double precision (check the "
                                        "sphere sizes and length_unit)",
                                        mass, inertia.x(), inertia.y(), inertia.z(), shape.bounding_radius));
  }
  for (const auto& b : pending)
    if (!b.fixed) check_step_travel(TomlReader(*b.table, b.prefix, ctx.file), shapes[b.shape], b.v, b.w, config.time_step);

  double max_radius = 0;
  for (const auto& b : pending) max_radius = std::max(max_radius, shapes[b.shape].max_radius());
  if (config.cell_size > 0 && config.cell_size < 2 * max_radius)
    sim.fail_at(*sim.node("cell_size"), "cell_size",
                fmt::format("{} m is below the largest sphere diameter {} m", config.cell_size, 2 * max_radius));

  if (const toml::table* out = root.table("output")) scene.output = read_output(TomlReader(*out, "output", ctx.file));
  // A fast-forward must not jump into the proximity window the recorder samples densely.
  if (scene.output.trigger == SampleTrigger::proximity) config.fast_forward_margin = scene.output.trigger_margin;

  scene.world = std::make_unique<World>(config, materials, pairs, shapes);
  for (const auto& b : pending) {
    const std::size_t i = scene.world->add_body(b.shape, b.material, b.x, b.v, b.q, b.w, b.id);
    scene.world->bodies().fixed[i] = b.fixed ? 1 : 0;
  }
  if (const toml::array* walls = root.array("walls")) {
    read_walls(*walls, material_ids, *scene.world, ctx);
    for (const auto& b : pending)
      for (const auto& w : scene.world->walls())
        if (!pairs.defined(b.material, w.material))
          root.fail("interactions", fmt::format("no interaction for materials '{}' and '{}'",
                                                materials[b.material].name, materials[w.material].name));
  }

  if (const toml::table* init = root.table("initial")) {
    TomlReader r(*init, "initial", ctx.file);
    scene.initial_checkpoint = resolve(ctx, r.string("checkpoint"));
    r.reject_unknown_keys();
  }
  root.reject_unknown_keys();

  scene.settings = {{"time_step", config.time_step},
                    {"rayleigh_time_step", rayleigh},
                    {"duration", scene.duration},
                    {"gravity", {config.gravity.x(), config.gravity.y(), config.gravity.z()}},
                    {"bodies", pending.size()},
                    {"walls", scene.world->walls().size()},
                    {"threads", config.threads},
                    {"fast_forward", config.fast_forward},
                    {"exact_free_flight", config.exact_free_flight},
                    {"energy_budget", config.track_energy}};
  return scene;
}

}  // namespace

Scene load_scene_text(const std::string& text, const std::filesystem::path& source_name,
                      const std::vector<std::string>& overrides) {
  Context ctx{source_name.string(), source_name.has_parent_path() ? source_name.parent_path() : "."};
  toml::table doc;
  try {
    doc = toml::parse(text, source_name.string());
  } catch (const toml::parse_error& e) {
    throw InputError(ctx.file, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
  for (const auto& o : overrides) apply_override(doc, o);
  Scene scene = build_scene(doc, ctx);
  if (scene.initial_checkpoint) {
    const std::string text_cp = read_file(*scene.initial_checkpoint);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text_cp);
      scene.world->restore(io::parse_checkpoint(j));
      if (j.contains("sampling")) scene.initial_sampling = j.at("sampling");
    } catch (const nlohmann::json::exception& e) {
      throw InputError(scene.initial_checkpoint->string(), 0, "", fmt::format("not a valid checkpoint: {}", e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.initial_checkpoint->string(), 0, "", e.what());
    }
  } else {
    scene.world->initialize();
  }
  return scene;
}

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  return load_scene_text(read_file(file), file, overrides);
}

}  // namespace cordem::scene
