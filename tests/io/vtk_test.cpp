// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// VTK writers: the numbers written parse back exactly, tags balance, bad arrays are refused.
#include "io/vtk.hpp"

#include "support/run_command.hpp"
#include "support/vtk_arrays.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace cordem::io {
namespace {

using testing::data_array;
using testing::tags_balance;

TEST(Vtk, SpheresWriteCentresRadiusAndArraysThatParseBack) {
  const auto dir = testing::scratch_dir("Vtk.Spheres");
  const std::vector<Vec3> c{Vec3(0.1, -2.5e-3, 3), Vec3(1.0 / 3.0, 2e-9, -7)};
  const std::vector<double> r{1.9e-3, 0.1 + 0.2};
  const std::vector<Vec3> vel{Vec3(1, 2, 3), Vec3(-4, 5.5, 6e10)};
  const std::vector<PointDataArray> extra{PointDataArray::vectors("velocity", vel),
                                          PointDataArray::scalars("body", std::vector<double>{0, 1})};
  write_vtp_spheres(dir / "s.vtp", c, r, extra);
  const std::string xml = testing::slurp(dir / "s.vtp");
  EXPECT_TRUE(tags_balance(xml));
  EXPECT_NE(xml.find("NumberOfPoints=\"2\""), std::string::npos);
  const auto radius = data_array(xml, "Name=\"radius\"");
  ASSERT_EQ(radius.size(), 2u);
  EXPECT_EQ(radius[0], r[0]);  // round-trip precision: exact
  EXPECT_EQ(radius[1], r[1]);
  const auto v = data_array(xml, "Name=\"velocity\"");
  ASSERT_EQ(v.size(), 6u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(v[static_cast<std::size_t>(3 + k)], vel[1][k]);
  const auto pts = data_array(xml, "type=\"Float64\" NumberOfComponents=\"3\"");  // the unnamed Points array
  ASSERT_EQ(pts.size(), 6u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(pts[static_cast<std::size_t>(3 + k)], c[1][k]);
  EXPECT_EQ(data_array(xml, "Name=\"offsets\""), (std::vector<double>{1, 2}));
}

TEST(Vtk, MeshWritesTrianglesWithOffsets) {
  const auto dir = testing::scratch_dir("Vtk.Mesh");
  geometry::TriangleMesh m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0.5)};
  m.triangles = {{0, 1, 2}, {1, 3, 2}};
  write_vtp_mesh(dir / "m.vtp", m);
  const std::string xml = testing::slurp(dir / "m.vtp");
  EXPECT_TRUE(tags_balance(xml));
  EXPECT_EQ(data_array(xml, "Name=\"connectivity\""), (std::vector<double>{0, 1, 2, 1, 3, 2}));
  EXPECT_EQ(data_array(xml, "Name=\"offsets\""), (std::vector<double>{3, 6}));
  EXPECT_EQ(data_array(xml, "type=\"Float64\" NumberOfComponents=\"3\"").at(11), 0.5);
}

TEST(Vtk, PvdListsTimesAndEscapedFileNames) {
  const auto dir = testing::scratch_dir("Vtk.Pvd");
  const std::vector<PvdEntry> e{{0.0, "frame_0.vtp"}, {1.5e-4, "a&b/frame_1.vtp"}};
  write_pvd(dir / "run.pvd", e);
  const std::string xml = testing::slurp(dir / "run.pvd");
  EXPECT_TRUE(tags_balance(xml));
  EXPECT_NE(xml.find("timestep=\"0.00015\""), std::string::npos);
  EXPECT_NE(xml.find("file=\"a&amp;b/frame_1.vtp\""), std::string::npos);
}

TEST(Vtk, RefusesMismatchedOrNonFiniteArrays) {
  const auto dir = testing::scratch_dir("Vtk.Bad");
  const std::vector<Vec3> p{Vec3::Zero(), Vec3::Ones()};
  const std::vector<double> one{1.0};
  const std::vector<PointDataArray> short_array{PointDataArray::scalars("a", one)};
  EXPECT_THROW(write_vtp_points(dir / "x.vtp", p, short_array), std::invalid_argument);
  const std::vector<PointDataArray> twice{PointDataArray::scalars("a", std::vector<double>{1, 2}),
                                          PointDataArray::scalars("a", std::vector<double>{1, 2})};
  EXPECT_THROW(write_vtp_points(dir / "x.vtp", p, twice), std::invalid_argument);
  const std::vector<PointDataArray> nan{PointDataArray::scalars("a", std::vector<double>{1, std::nan("")})};
  EXPECT_THROW(write_vtp_points(dir / "x.vtp", p, nan), std::invalid_argument);
  EXPECT_THROW(write_vtp_spheres(dir / "x.vtp", p, one), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.vtp"));
}

}  // namespace
}  // namespace cordem::io
