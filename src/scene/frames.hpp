// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Pictures of a run (docs/formats.md, "VTK frames"): ParaView frames of the spheres, the bodies and the contacts with
// their motion and force arrays, the walls as surfaces and a ParaView state; and the geometry files that
// `cordem view` reads (shapes.csv, walls.csv). The same writer serves `simulate` (from a World) and `collide --vtk`
// (from the sampled collision record).
#pragma once

#include "body/wall.hpp"
#include "geometry/clump_template.hpp"
#include "integrate/world.hpp"
#include "io/vtk.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cordem::scene {

/// One body at one instant: centre of mass, orientation (body -> space), velocities in the space frame.
struct FrameBody {
  std::int64_t id = 0;
  const geometry::ClumpTemplate* shape = nullptr;  // its spheres, in the body (principal) frame
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
  double mass = 0;
  double translational_energy = 0, rotational_energy = 0;
};

/// One element contact at one instant, as contacts.csv has it (docs/formats.md).
struct FrameContact {
  std::int64_t body_a = 0;
  std::int64_t body_b = 0;       // < 0: wall number -1 - body_b
  std::uint32_t sphere_a = 0;    // sphere of body a's template
  std::uint32_t sphere_b = 0;    // sphere of body b's template, or the wall's element
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();   // from b into a
  double overlap = 0;
  double normal_elastic = 0, normal_damping = 0;
  Vec3 tangential = Vec3::Zero();  // on a
  Vec3 force_on_a() const { return (normal_elastic + normal_damping) * normal + tangential; }
};

struct Frame {
  double time = 0;
  std::vector<FrameBody> bodies;
  std::vector<FrameContact> contacts;
};

/// The world's bodies and contacts now.
Frame world_frame(const integrate::World& world);

/// The region a run's pictures show (centre, half-width): an infinite plane is drawn as a square of this half-width.
struct ViewRegion {
  Vec3 centre = Vec3::Zero();
  double half_extent = 0.1;
};

/// Bodies' bounding spheres and the finite walls at the start; half-width 1.5 times the size of their box.
ViewRegion view_region(const integrate::World& world);

/// The wall as triangles: a rectangle two, a box twelve (outward), a mesh as it is, a plane a square of the region's
/// half-width about the region centre's projection.
geometry::TriangleMesh wall_surface(const body::Wall& wall, const ViewRegion& region);

/// Writes DIR/shapes.csv (template,sphere,x,y,z,r: each template's spheres in its body frame, metres) and, when there
/// are walls, DIR/walls.csv (wall,x1,y1,z1,x2,y2,z2,x3,y3,z3: each wall's triangles): the geometry that bodies.csv's
/// poses move and that `cordem view` draws.
void write_scene_geometry(const std::filesystem::path& dir,
                          const std::vector<const geometry::ClumpTemplate*>& shapes,
                          const std::vector<body::Wall>& walls, const ViewRegion& region);

/// A ParaView time series in DIR: vtk/frame_NNNNNN.vtp (spheres), vtk/bodies_NNNNNN.vtp (centres of mass),
/// vtk/contacts_NNNNNN.vtp (contact points), vtk/walls.vtm (one block per wall), and at finish() frames.pvd,
/// bodies.pvd, contacts.pvd and the ParaView state frames.pvsm.
class VtkSeries {
 public:
  /// Writes the walls at once (they do not move).
  VtkSeries(std::filesystem::path dir, const std::vector<body::Wall>& walls, const ViewRegion& region);
  void write(const Frame& frame);
  void finish() const;
  std::size_t frames() const { return spheres_.size(); }

 private:
  std::filesystem::path dir_;
  ViewRegion region_;
  bool walls_ = false;
  std::vector<io::PvdEntry> spheres_, bodies_, contacts_;
  double largest_body_ = 0, largest_speed_ = 0, largest_force_ = 0;  // over all frames, for the state's arrows
};

}  // namespace cordem::scene
