// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/frames.hpp"

#include "core/atomic_file.hpp"
#include "io/csv.hpp"
#include "scene/paraview_state.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace cordem::scene {

namespace {

using io::format_double;
using io::PointDataArray;

Vec3 sphere_centre(const FrameBody& b, std::size_t k) { return b.position + b.orientation * b.shape->local_center[k]; }

geometry::TriangleMesh quad(const Vec3& c, const Vec3& u, const Vec3& v, const Vec3& normal) {
  geometry::TriangleMesh m;
  m.vertices = {c - u - v, c + u - v, c + u + v, c - u + v};
  // Counter-clockwise about the normal, so the surface's front faces the particle side.
  if (u.cross(v).dot(normal) >= 0)
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
  else
    m.triangles = {{0, 2, 1}, {0, 3, 2}};
  return m;
}

}  // namespace

Frame world_frame(const integrate::World& world) {
  Frame f;
  f.time = world.time();
  const auto& b = world.bodies();
  f.bodies.reserve(b.size());
  for (std::size_t i = 0; i < b.size(); ++i)
    f.bodies.push_back({b.user_id[i], &world.shapes()[b.shape[i]], b.position[i], b.orientation[i], b.velocity[i],
                        b.angular_velocity[i], b.mass[i], b.translational_energy(i), b.rotational_energy(i)});
  for (const auto& c : world.contacts()) {
    FrameContact fc;
    fc.body_a = b.user_id[world.sphere_body(c.sphere_a)];
    fc.sphere_a = world.sphere_local(c.sphere_a);
    if (c.is_wall()) {
      fc.body_b = -1 - static_cast<std::int64_t>(c.wall);
      fc.sphere_b = c.sphere_b;
    } else {
      fc.body_b = b.user_id[world.sphere_body(c.sphere_b)];
      fc.sphere_b = world.sphere_local(c.sphere_b);
    }
    fc.point = c.point;
    fc.normal = c.normal;
    fc.overlap = c.overlap;
    fc.normal_elastic = c.normal_elastic;
    fc.normal_damping = c.normal_damping;
    fc.tangential = c.tangential;
    f.contacts.push_back(fc);
  }
  return f;
}

ViewRegion view_region(const integrate::World& world) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  const auto add = [&](const Vec3& p, double r) {
    lo = lo.cwiseMin(p - Vec3::Constant(r));
    hi = hi.cwiseMax(p + Vec3::Constant(r));
  };
  const auto& b = world.bodies();
  for (std::size_t i = 0; i < b.size(); ++i) add(b.position[i], world.shapes()[b.shape[i]].bounding_radius);
  const ViewRegion none;
  for (const auto& w : world.walls())
    if (!std::holds_alternative<body::PlaneWall>(w.geometry))
      for (const Vec3& p : wall_surface(w, none).vertices) add(p, 0);
  ViewRegion r;
  if (lo.x() > hi.x()) return r;  // nothing to bound: the default square
  r.centre = 0.5 * (lo + hi);
  // Bodies move: an infinite plane gets room for them to travel a size or so beyond where they start.
  r.half_extent = std::max(1.5 * (hi - lo).maxCoeff(), 1e-3);
  return r;
}

geometry::TriangleMesh wall_surface(const body::Wall& wall, const ViewRegion& region) {
  return std::visit(
      [&](const auto& g) -> geometry::TriangleMesh {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, body::PlaneWall>) {
          const Vec3 n = g.normal.normalized();
          const Vec3 u = n.unitOrthogonal(), v = n.cross(u);
          const Vec3 c = region.centre - (region.centre - g.point).dot(n) * n;
          return quad(c, region.half_extent * u, region.half_extent * v, n);
        } else if constexpr (std::is_same_v<G, body::RectangleWall>) {
          return quad(g.center, g.half_u * g.axis_u, g.half_v * g.axis_v, g.normal);
        } else if constexpr (std::is_same_v<G, body::SolidBoxWall>) {
          geometry::TriangleMesh m;
          for (int k = 0; k < 8; ++k) {
            const Vec3 corner((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1);
            m.vertices.push_back(g.center + g.orientation * corner.cwiseProduct(g.half_size));
          }
          // Faces of the unit cube by corner bits (x = 1, y = 2, z = 4), counter-clockwise seen from outside.
          m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                         {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
          return m;
        } else {
          return *g.mesh;
        }
      },
      wall.geometry);
}

void write_scene_geometry(const std::filesystem::path& dir, const std::vector<const geometry::ClumpTemplate*>& shapes,
                          const std::vector<body::Wall>& walls, const ViewRegion& region) {
  std::string text = "template,sphere,x,y,z,r\n";
  for (const geometry::ClumpTemplate* s : shapes)
    for (std::size_t k = 0; k < s->radius.size(); ++k) {
      const Vec3& c = s->local_center[k];
      text += io::csv_line({s->name, std::to_string(k), format_double(c.x()), format_double(c.y()), format_double(c.z()),
                            format_double(s->radius[k])});
    }
  write_file_atomic(dir / "shapes.csv", text);
  if (walls.empty()) return;
  text = "wall,x1,y1,z1,x2,y2,z2,x3,y3,z3\n";
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const geometry::TriangleMesh m = wall_surface(walls[w], region);
    for (const auto& t : m.triangles) {
      std::vector<std::string> row{std::to_string(w)};
      for (const auto v : t)
        for (int k = 0; k < 3; ++k) row.push_back(format_double(m.vertices[v][k]));
      text += io::csv_line(row);
    }
  }
  write_file_atomic(dir / "walls.csv", text);
}

VtkSeries::VtkSeries(std::filesystem::path dir, const std::vector<body::Wall>& walls, const ViewRegion& region)
    : dir_(std::move(dir)), region_(region), walls_(!walls.empty()) {
  std::filesystem::create_directories(dir_ / "vtk");
  std::vector<io::VtmBlock> blocks;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const geometry::TriangleMesh m = wall_surface(walls[w], region);
    const std::vector<double> id(m.triangles.size(), static_cast<double>(w));
    const std::vector<PointDataArray> cells{PointDataArray::scalars("wall_id", id)};
    const std::string file = fmt::format("wall_{:03d}.vtp", w);
    io::write_vtp_mesh(dir_ / "vtk" / file, m, cells);
    blocks.push_back({walls[w].name.empty() ? fmt::format("wall_{}", w) : walls[w].name, file});
  }
  if (!walls.empty()) io::write_vtm(dir_ / "vtk" / "walls.vtm", blocks);
}

void VtkSeries::write(const Frame& frame) {
  std::map<std::int64_t, std::size_t> first_sphere;  // body id -> index of its first sphere in this frame
  std::size_t n_spheres = 0;
  for (const FrameBody& b : frame.bodies) {
    if (!b.shape) throw std::logic_error("VTK frame: a body without its shape");
    first_sphere[b.id] = n_spheres;
    n_spheres += b.shape->radius.size();
  }
  std::vector<Vec3> centres, velocity, angular_velocity, q_xyz, axis1, force(n_spheres, Vec3::Zero());
  std::vector<double> radius, body_id, sphere, q_w;
  for (const FrameBody& b : frame.bodies) {
    const Vec3 axis = b.orientation * Vec3::UnitX();  // principal axis of the smallest moment (a grain's long axis)
    for (std::size_t k = 0; k < b.shape->radius.size(); ++k) {
      const Vec3 c = sphere_centre(b, k);
      centres.push_back(c);
      radius.push_back(b.shape->radius[k]);
      body_id.push_back(static_cast<double>(b.id));
      sphere.push_back(static_cast<double>(k));
      velocity.push_back(b.velocity + b.angular_velocity.cross(c - b.position));  // of the sphere's centre
      angular_velocity.push_back(b.angular_velocity);
      q_w.push_back(b.orientation.w());
      q_xyz.emplace_back(b.orientation.x(), b.orientation.y(), b.orientation.z());
      axis1.push_back(axis);
    }
    largest_body_ = std::max(largest_body_, b.shape->bounding_radius);
    largest_speed_ = std::max(largest_speed_, b.velocity.norm());
  }
  // Contact forces on each sphere and each body: +F on a, -F on b (walls take theirs silently).
  std::map<std::int64_t, Vec3> body_force;  // Eigen leaves a default Vec3 unset: every body starts at zero
  for (const FrameBody& b : frame.bodies) body_force[b.id] = Vec3::Zero();
  std::vector<Vec3> c_point, c_force, c_normal, c_tangential;
  std::vector<double> c_body_a, c_body_b, c_sphere_a, c_sphere_b, c_fn, c_fe, c_fd, c_overlap;
  const auto sphere_of = [&](std::int64_t id, std::uint32_t local) {
    const auto it = first_sphere.find(id);
    if (it == first_sphere.end()) throw std::logic_error(fmt::format("VTK frame: a contact names body {}, not in the frame", id));
    return it->second + local;
  };
  for (const FrameContact& c : frame.contacts) {
    const Vec3 f = c.force_on_a();
    largest_force_ = std::max(largest_force_, f.norm());
    force[sphere_of(c.body_a, c.sphere_a)] += f;
    body_force.at(c.body_a) += f;
    if (c.body_b >= 0) {
      force[sphere_of(c.body_b, c.sphere_b)] -= f;
      body_force.at(c.body_b) -= f;
    }
    c_point.push_back(c.point);
    c_force.push_back(f);
    c_normal.push_back(c.normal);
    c_tangential.push_back(c.tangential);
    c_body_a.push_back(static_cast<double>(c.body_a));
    c_body_b.push_back(static_cast<double>(c.body_b));
    c_sphere_a.push_back(c.sphere_a);
    c_sphere_b.push_back(c.sphere_b);
    c_fn.push_back(c.normal_elastic + c.normal_damping);
    c_fe.push_back(c.normal_elastic);
    c_fd.push_back(c.normal_damping);
    c_overlap.push_back(c.overlap);
  }
  const std::size_t index = spheres_.size();
  const std::string spheres_file = fmt::format("frame_{:06d}.vtp", index);
  io::write_vtp_spheres(dir_ / "vtk" / spheres_file, centres, radius,
                        std::vector<PointDataArray>{
                            PointDataArray::scalars("body_id", body_id), PointDataArray::scalars("sphere", sphere),
                            PointDataArray::vectors("velocity", velocity),
                            PointDataArray::vectors("angular_velocity", angular_velocity),
                            PointDataArray::vectors("force", force), PointDataArray::scalars("q_w", q_w),
                            PointDataArray::vectors("q_xyz", q_xyz), PointDataArray::vectors("axis1", axis1)});
  spheres_.push_back({frame.time, "vtk/" + spheres_file});

  std::vector<Vec3> b_position, b_velocity, b_angular, b_force, b_axis1;
  std::vector<double> b_id, b_mass, b_ke_t, b_ke_r, b_bound;
  for (const FrameBody& b : frame.bodies) {
    b_position.push_back(b.position);
    b_velocity.push_back(b.velocity);
    b_angular.push_back(b.angular_velocity);
    b_force.push_back(body_force.at(b.id));
    b_axis1.push_back(b.orientation * Vec3::UnitX());
    b_id.push_back(static_cast<double>(b.id));
    b_mass.push_back(b.mass);
    b_ke_t.push_back(b.translational_energy);
    b_ke_r.push_back(b.rotational_energy);
    b_bound.push_back(b.shape->bounding_radius);
  }
  const std::string bodies_file = fmt::format("bodies_{:06d}.vtp", index);
  io::write_vtp_points(dir_ / "vtk" / bodies_file, b_position,
                       std::vector<PointDataArray>{
                           PointDataArray::scalars("body_id", b_id), PointDataArray::scalars("mass", b_mass),
                           PointDataArray::scalars("bounding_radius", b_bound),
                           PointDataArray::vectors("velocity", b_velocity),
                           PointDataArray::vectors("angular_velocity", b_angular),
                           PointDataArray::vectors("force", b_force), PointDataArray::scalars("ke_trans", b_ke_t),
                           PointDataArray::scalars("ke_rot", b_ke_r), PointDataArray::vectors("axis1", b_axis1)});
  bodies_.push_back({frame.time, "vtk/" + bodies_file});

  const std::string contacts_file = fmt::format("contacts_{:06d}.vtp", index);
  io::write_vtp_points(dir_ / "vtk" / contacts_file, c_point,
                       std::vector<PointDataArray>{
                           PointDataArray::scalars("body_a", c_body_a), PointDataArray::scalars("body_b", c_body_b),
                           PointDataArray::scalars("sphere_a", c_sphere_a), PointDataArray::scalars("sphere_b", c_sphere_b),
                           PointDataArray::vectors("force", c_force), PointDataArray::vectors("normal", c_normal),
                           PointDataArray::scalars("normal_force", c_fn), PointDataArray::scalars("fn_elastic", c_fe),
                           PointDataArray::scalars("fn_damping", c_fd), PointDataArray::vectors("tangential", c_tangential),
                           PointDataArray::scalars("overlap", c_overlap)});
  contacts_.push_back({frame.time, "vtk/" + contacts_file});
}

void VtkSeries::finish() const {
  if (spheres_.empty()) return;
  io::write_pvd(dir_ / "frames.pvd", spheres_);
  io::write_pvd(dir_ / "bodies.pvd", bodies_);
  io::write_pvd(dir_ / "contacts.pvd", contacts_);
  ParaviewStateInputs in;
  in.walls = walls_ ? "vtk/walls.vtm" : "";
  in.first_time = spheres_.front().time;
  in.last_time = spheres_.back().time;
  in.arrow_length = 2.0 * largest_body_;
  in.largest_speed = largest_speed_;
  in.largest_force = largest_force_;
  in.centre = region_.centre;
  in.half_extent = region_.half_extent;
  write_paraview_state(dir_ / "frames.pvsm", in);
}

}  // namespace cordem::scene
