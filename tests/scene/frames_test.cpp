// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// VTK frames against mechanics: the force arrays integrate to the momentum the velocity arrays show (velocity Verlet
// makes the trapezoid of the step forces exact), sphere velocities are the time derivative of sphere centres,
// boxes are closed outward surfaces of their volume, and the ParaView state names every file it opens.
#include "scene/frames.hpp"

#include "scene/paraview_state.hpp"
#include "support/run_command.hpp"
#include "support/vtk_arrays.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <array>
#include <regex>
#include <set>

namespace cordem::scene {
namespace {

using testing::data_array;

std::string frame_file(const std::filesystem::path& dir, const char* kind, std::size_t k) {
  return testing::slurp(dir / "vtk" / fmt::format("{}_{:06d}.vtp", kind, k));
}

Vec3 vec(const std::vector<double>& v, std::size_t i) { return Vec3(v.at(3 * i), v.at(3 * i + 1), v.at(3 * i + 2)); }

TEST(VtkFrames, ContactForcesIntegrateToTheMomentumChange) {
  // Two unequal spheres collide head-on and obliquely, with damping and friction; no gravity, so the contact force
  // is the whole force and m (v_end - v_0) = sum over steps of dt (F_n + F_n+1) / 2 holds to rounding.
  const body::Material m = testing::make_material(1e8, 0.3, 1200);
  body::Interaction inter;
  inter.restitution = 0.5;
  inter.static_friction = 0.4;
  const double dt = 5e-7;  // 1.3 % of the Rayleigh time step
  integrate::World world = testing::make_world({m}, inter, {testing::sphere_shape(2e-3), testing::sphere_shape(3e-3)}, dt);
  // 20 um apart along the line of centres, which is 11.5 deg off the approach direction.
  world.add_body(0, 0, Vec3(-2.0e-3, 0, 0.5e-3), Vec3(0.8, 0, 0), Quat::Identity(), Vec3::Zero(), 7);
  world.add_body(1, 0, Vec3(2.9194e-3, 0, -0.5e-3), Vec3(-0.5, 0.1, 0), Quat::Identity(), Vec3::Zero(), 9);
  world.initialize();
  const auto dir = testing::scratch_dir("VtkFrames.Momentum");
  VtkSeries series(dir, world.walls(), view_region(world));
  series.write(world_frame(world));
  int touching_steps = 0;
  for (int s = 0; s < 2000 && (touching_steps == 0 || !world.contacts().empty()); ++s) {
    world.step();
    series.write(world_frame(world));
    touching_steps += world.contacts().empty() ? 0 : 1;
  }
  series.finish();
  ASSERT_GT(touching_steps, 20);
  ASSERT_TRUE(world.contacts().empty()) << "the spheres should have separated";

  std::array<Vec3, 2> impulse{Vec3::Zero(), Vec3::Zero()}, previous{};
  double contact_impulse_on_7 = 0;
  for (std::size_t k = 0; k < series.frames(); ++k) {
    const std::string xml = frame_file(dir, "bodies", k);
    const auto force = data_array(xml, "Name=\"force\"");
    for (std::size_t b = 0; b < 2; ++b) {
      if (k > 0) impulse[b] += 0.5 * dt * (previous[b] + vec(force, b));
      previous[b] = vec(force, b);
    }
    // The contacts' own force arrays (on body a = 7) carry the same force, and the spheres' arrays too.
    const std::string contacts = frame_file(dir, "contacts", k);
    const auto f_contact = data_array(contacts, "Name=\"force\"");
    Vec3 sum = Vec3::Zero();
    for (std::size_t c = 0; c < f_contact.size() / 3; ++c) sum += vec(f_contact, c);
    EXPECT_NEAR((sum - vec(force, 0)).norm(), 0.0, 1e-12 * (1 + sum.norm())) << "frame " << k;
    const auto f_sphere = data_array(frame_file(dir, "frame", k), "Name=\"force\"");
    EXPECT_NEAR((vec(f_sphere, 1) - vec(force, 1)).norm(), 0.0, 1e-12 * (1 + sum.norm()));
    contact_impulse_on_7 += sum.norm();
  }
  ASSERT_GT(contact_impulse_on_7, 0.0);
  const auto first = data_array(frame_file(dir, "bodies", 0), "Name=\"velocity\"");
  const auto last = data_array(frame_file(dir, "bodies", series.frames() - 1), "Name=\"velocity\"");
  const auto mass = data_array(frame_file(dir, "bodies", 0), "Name=\"mass\"");
  for (std::size_t b = 0; b < 2; ++b) {
    const Vec3 dp = mass.at(b) * (vec(last, b) - vec(first, b));
    EXPECT_GT(dp.norm(), 1e-6);
    EXPECT_NEAR((dp - impulse[b]).norm(), 0.0, 1e-9 * dp.norm()) << "body " << b;
  }
  // Newton's third law between the two bodies' arrays.
  EXPECT_NEAR((impulse[0] + impulse[1]).norm(), 0.0, 1e-9 * impulse[0].norm());
}

TEST(VtkFrames, SphereVelocitiesAreTheRateOfChangeOfSphereCentres) {
  const body::Material m = testing::make_material(1e8, 0.3, 1200);
  const double dt = 1e-5;
  integrate::World world = testing::make_world(
      {m}, body::Interaction{}, {testing::clump_shape({Vec3(-2e-3, 0, 0), Vec3(1e-3, 1e-3, 0), Vec3(2e-3, -1e-3, 1e-3)}, {1.5e-3, 1e-3, 1.2e-3})}, dt);
  world.add_body(0, 0, Vec3::Zero(), Vec3(0.3, -0.2, 0.1), Quat::Identity(), Vec3(40, -25, 60), 1);
  world.initialize();
  const auto dir = testing::scratch_dir("VtkFrames.SphereVelocity");
  VtkSeries series(dir, world.walls(), view_region(world));
  series.write(world_frame(world));
  world.step();
  series.write(world_frame(world));
  series.finish();
  // The centres in the frame are the world's own (integrate::World::sphere_center), computed apart from the writer.
  const std::string now = frame_file(dir, "frame", 1), before = frame_file(dir, "frame", 0);
  const auto centres_now = data_array(now, "type=\"Float64\" NumberOfComponents=\"3\" format");
  const auto centres_before = data_array(before, "type=\"Float64\" NumberOfComponents=\"3\" format");
  const auto v_now = data_array(now, "Name=\"velocity\""), v_before = data_array(before, "Name=\"velocity\"");
  for (std::uint32_t s = 0; s < 3; ++s) {
    EXPECT_NEAR((vec(centres_now, s) - world.sphere_center(s)).norm(), 0.0, 1e-15);
    const Vec3 rate = (vec(centres_now, s) - vec(centres_before, s)) / dt;
    const Vec3 mean = 0.5 * (vec(v_now, s) + vec(v_before, s));
    // A free rotation's chord against its tangents: O((w dt)^2) of w r, here below 1e-6 of the speed.
    EXPECT_NEAR((rate - mean).norm(), 0.0, 1e-5 * mean.norm()) << "sphere " << s;
  }
  EXPECT_EQ(data_array(now, "Name=\"angular_velocity\"").size(), 9u);
}

// Volume enclosed by a closed triangle surface (divergence theorem): positive when the triangles face outward.
double enclosed_volume(const geometry::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

TEST(VtkFrames, WallSurfaces) {
  body::Wall box;
  box.name = "plate";
  box.geometry = body::SolidBoxWall{Vec3(0.1, -0.2, 0.3), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())),
                                    Vec3(0.05, 0.01, 0.002)};
  const geometry::TriangleMesh b = wall_surface(box, ViewRegion{});
  ASSERT_EQ(b.triangles.size(), 12u);
  EXPECT_NEAR(enclosed_volume(b), 8 * 0.05 * 0.01 * 0.002, 1e-15);

  body::Wall plane;
  plane.geometry = body::PlaneWall{Vec3(0, 0, -0.01), Vec3(0, 1, 1).normalized()};
  const ViewRegion region{Vec3(0.2, 0.1, 0.3), 0.05};
  const geometry::TriangleMesh p = wall_surface(plane, region);
  for (const Vec3& v : p.vertices) EXPECT_NEAR((v - Vec3(0, 0, -0.01)).dot(Vec3(0, 1, 1).normalized()), 0.0, 1e-15);
  for (std::size_t t = 0; t < p.triangles.size(); ++t)
    EXPECT_NEAR(geometry::face_normal(p, t).dot(Vec3(0, 1, 1).normalized()), 1.0, 1e-12);  // faces the particles
  double area = 0;
  for (std::size_t t = 0; t < p.triangles.size(); ++t) area += geometry::triangle_area(p, t);
  EXPECT_NEAR(area, 4 * 0.05 * 0.05, 1e-15);

  body::Wall rect;
  rect.geometry = body::RectangleWall{Vec3::Zero(), Vec3(0, 0, -1), Vec3::UnitX(), Vec3::UnitY(), 0.02, 0.03, false};
  const geometry::TriangleMesh r = wall_surface(rect, region);
  for (std::size_t t = 0; t < r.triangles.size(); ++t) EXPECT_NEAR(geometry::face_normal(r, t).z(), -1.0, 1e-12);
}

TEST(VtkFrames, WallsAreNamedBlocksAndTheStateOpensEveryFile) {
  const body::Material m = testing::make_material(1e8, 0.3, 1200);
  integrate::World world = testing::make_world({m}, body::Interaction{}, {testing::sphere_shape(1e-3)}, 1e-6);
  testing::add_ground(world, 0);
  body::Wall box;
  box.name = "plate_left";
  box.geometry = body::SolidBoxWall{Vec3(0, 0, 0.01), Quat::Identity(), Vec3(0.01, 0.01, 0.001)};
  world.add_wall(box);
  world.add_body(0, 0, Vec3(0, 0, 0.02), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 1);
  world.initialize();
  const auto dir = testing::scratch_dir("VtkFrames.State");
  VtkSeries series(dir, world.walls(), view_region(world));
  series.write(world_frame(world));
  series.finish();
  const std::string vtm = testing::slurp(dir / "vtk" / "walls.vtm");
  EXPECT_TRUE(testing::tags_balance(vtm));
  EXPECT_NE(vtm.find("name=\"ground\" file=\"wall_000.vtp\""), std::string::npos);
  EXPECT_NE(vtm.find("name=\"plate_left\" file=\"wall_001.vtp\""), std::string::npos);
  EXPECT_EQ(data_array(testing::slurp(dir / "vtk" / "wall_001.vtp"), "Name=\"wall_id\""), std::vector<double>(12, 1.0));
  const std::string state = testing::slurp(dir / "frames.pvsm");
  EXPECT_TRUE(testing::tags_balance(state));
  for (const char* file : {"frames.pvd", "bodies.pvd", "contacts.pvd", "vtk/walls.vtm"}) {
    EXPECT_NE(state.find(fmt::format("value=\"{}\"", file)), std::string::npos) << file;
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  // Every proxy the state refers to is defined in it.
  const std::regex ref(R"(<Proxy value="(\d+)\")"), def(R"(<Proxy group="[a-z_]+" type="\w+" id="(\d+)\")");
  std::set<std::string> defined;
  for (auto it = std::sregex_iterator(state.begin(), state.end(), def); it != std::sregex_iterator(); ++it) defined.insert((*it)[1]);
  for (auto it = std::sregex_iterator(state.begin(), state.end(), ref); it != std::sregex_iterator(); ++it)
    EXPECT_TRUE(defined.count((*it)[1])) << "proxy " << (*it)[1];
}

}  // namespace
}  // namespace cordem::scene
