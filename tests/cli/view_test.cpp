// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// `collide --vtk`, `simulate` frames and `cordem view`: --vtk adds files and changes none of collide's own, the page
// carries the run it was made from (frames, poses, energies recomputed here from bodies.csv), bad folders are refused.
#include "support/run_command.hpp"
#include "support/vtk_arrays.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

namespace cordem {
namespace {

namespace fs = std::filesystem;
using testing::run_cordem;
using testing::slurp;

// Rows of a CSV with a header, as maps from column to text.
std::vector<std::map<std::string, std::string>> csv_rows(const fs::path& p) {
  std::istringstream in(slurp(p));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    std::stringstream cells(line);
    for (const auto& name : header) std::getline(cells, row[name], ',');
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json page_data(const fs::path& html) {
  const std::string page = slurp(html);
  const std::string open = "<script type=\"application/json\" id=\"cordem-data\">";
  const std::size_t a = page.find(open), b = page.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return nlohmann::json::parse(page.substr(a + open.size(), b - a - open.size()));
}

std::size_t pvd_entries(const fs::path& p) {
  const std::string text = slurp(p);
  std::size_t n = 0;
  for (std::size_t pos = text.find("<DataSet"); pos != std::string::npos; pos = text.find("<DataSet", pos + 1)) ++n;
  return n;
}

TEST(CollideVtk, AddsFramesAndLeavesCollideOutputAsItWas) {
  const fs::path dir = testing::scratch_dir("CollideVtk");
  const std::string run = "collide --angle 60 --velocity 0.9 --cor 0.45 --out ";
  ASSERT_EQ(run_cordem(run + (dir / "plain").string()).exit_code, 0);
  const auto r = run_cordem(run + (dir / "vtk").string() + " --vtk");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"bodies.csv", "contacts.csv", "body_properties.csv", "shapes.csv"})
    EXPECT_EQ(slurp(dir / "plain" / f), slurp(dir / "vtk" / f)) << f;
  auto a = nlohmann::json::parse(slurp(dir / "plain" / "collide.json"));
  auto b = nlohmann::json::parse(slurp(dir / "vtk" / "collide.json"));
  a["run"].erase("wall_s");
  b["run"].erase("wall_s");
  EXPECT_EQ(a, b);
  EXPECT_FALSE(fs::exists(dir / "plain" / "frames.pvd"));

  // One frame per sample of the export, spheres of both grains in each.
  std::set<std::string> times;
  for (const auto& row : csv_rows(dir / "vtk" / "bodies.csv")) times.insert(row.at("t"));
  EXPECT_EQ(pvd_entries(dir / "vtk" / "frames.pvd"), times.size());
  EXPECT_EQ(pvd_entries(dir / "vtk" / "contacts.pvd"), times.size());
  EXPECT_EQ(pvd_entries(dir / "vtk" / "bodies.pvd"), times.size());
  const std::size_t spheres = csv_rows(dir / "vtk" / "shapes.csv").size();
  EXPECT_EQ(testing::data_array(slurp(dir / "vtk" / "vtk" / "frame_000000.vtp"), "Name=\"radius\"").size(), 2 * spheres);
  EXPECT_TRUE(fs::exists(dir / "vtk" / "frames.pvsm"));
  EXPECT_FALSE(fs::exists(dir / "vtk" / "vtk" / "walls.vtm")) << "direct mode has no walls";

  const auto e = run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --vtk");
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("--vtk"), std::string::npos) << e.err;
}

TEST(View, PageCarriesTheRunItWasMadeFrom) {
  const fs::path dir = testing::scratch_dir("View.Collide");
  ASSERT_EQ(run_cordem("collide --angle 45 --velocity 0.9 --cor 0.6 --out " + dir.string()).exit_code, 0);
  const auto r = run_cordem("view " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json run = page_data(dir / "view.html");
  const auto rows = csv_rows(dir / "bodies.csv");
  std::map<std::string, double> mass;
  for (const auto& p : csv_rows(dir / "body_properties.csv")) mass[p.at("id")] = std::stod(p.at("mass"));
  // Kinetic energy 1/2 m v^2 of each sample from the velocities, apart from the file's ke_trans column.
  std::vector<double> times, kinetic;
  for (const auto& row : rows) {
    const double t = std::stod(row.at("t"));
    if (times.empty() || t != times.back()) times.push_back(t), kinetic.push_back(0.0);
    const double v2 = std::pow(std::stod(row.at("vx")), 2) + std::pow(std::stod(row.at("vy")), 2) + std::pow(std::stod(row.at("vz")), 2);
    kinetic.back() += 0.5 * mass.at(row.at("id")) * v2;
  }
  ASSERT_EQ(run["times"].size(), times.size());
  ASSERT_EQ(run["bodies"].size(), 2u);
  const auto& ke = run["energy"]["translational kinetic"];
  for (std::size_t i = 0; i < times.size(); i += 25) {
    EXPECT_NEAR(run["times"][i].get<double>(), times[i], 1e-15);
    EXPECT_NEAR(ke[i].get<double>(), kinetic[i], 1e-5 * kinetic[i]) << "sample " << i;
  }
  // Poses: body 1's centre in the first frame, and the grain's spheres as many as its template has.
  EXPECT_NEAR(run["poses"][0][0].get<double>(), std::stod(rows[0].at("x")), 1e-6 * std::abs(std::stod(rows[0].at("x"))));
  EXPECT_EQ(run["shapes"]["grain"].size(), csv_rows(dir / "shapes.csv").size());
  // The collision stores elastic energy only while the grains touch, and its arrow exists only then.
  const auto& elastic = run["energy"]["elastic (contacts)"];
  EXPECT_EQ(elastic.front().get<double>(), 0.0);
  EXPECT_EQ(elastic.back().get<double>(), 0.0);
  double peak = 0;
  std::size_t with_arrow = 0;
  for (std::size_t i = 0; i < elastic.size(); ++i) {
    peak = std::max(peak, elastic[i].get<double>());
    with_arrow += run["arrows"][i].empty() ? 0 : 1;
    EXPECT_EQ(run["arrows"][i].empty(), elastic[i].get<double>() == 0.0) << "sample " << i;
  }
  EXPECT_GT(peak, 0.01 * kinetic.front());
  EXPECT_GT(with_arrow, 5u);
  // Dissipation: the sum of the energies ends below where it starts (input COR 0.6).
  EXPECT_LT(run["energy"]["sum"].back().get<double>(), run["energy"]["sum"].front().get<double>());
  // The page needs no network: three.js is inside it.
  const std::string page = slurp(dir / "view.html");
  EXPECT_NE(page.find("\"three\": \"data:text/javascript;base64,"), std::string::npos);
  EXPECT_FALSE(std::regex_search(page, std::regex(R"(<(script|link|img)[^>]*(src|href)="(https?:)?//)")));

  const auto other = run_cordem("view " + dir.string() + " --out " + (dir / "other.html").string() + " --quiet");
  EXPECT_EQ(other.exit_code, 0);
  EXPECT_TRUE(other.out.empty());
  EXPECT_EQ(slurp(dir / "other.html"), slurp(dir / "view.html"));
}

TEST(View, SimulateFolderWithWalls) {
  const fs::path dir = testing::scratch_dir("View.Simulate");
  const std::string scene = (testing::source_dir() / "examples" / "sphere_on_plane.toml").string();
  const auto s = run_cordem("simulate " + scene + " --out " + dir.string() + " --quiet --set output.vtk=true");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  ASSERT_TRUE(fs::exists(dir / "walls.csv"));
  ASSERT_TRUE(fs::exists(dir / "vtk" / "walls.vtm"));
  const std::string state = slurp(dir / "frames.pvsm");
  EXPECT_TRUE(testing::tags_balance(state));
  const auto r = run_cordem("view " + dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json run = page_data(dir / "view.html");
  EXPECT_EQ(run["walls"].size(), csv_rows(dir / "walls.csv").size());
  EXPECT_GT(run["walls"].size(), 0u);
  EXPECT_EQ(pvd_entries(dir / "frames.pvd"), pvd_entries(dir / "bodies.pvd"));
}

TEST(View, RefusesFoldersItCannotShow) {
  const fs::path dir = testing::scratch_dir("View.Bad");
  const auto missing = run_cordem("view " + (dir / "nowhere").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nowhere"), std::string::npos) << missing.err;
  fs::create_directories(dir / "old");
  std::ofstream(dir / "old" / "body_properties.csv") << "id,template,material,mass,i1,i2,i3,radius_bound\n1,grain,maize,1,1,1,1,0\n";
  std::ofstream(dir / "old" / "bodies.csv") << "t,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ke_trans,ke_rot\n";
  const auto old = run_cordem("view " + (dir / "old").string());
  EXPECT_EQ(old.exit_code, 2);
  EXPECT_NE(old.err.find("shapes.csv"), std::string::npos) << old.err;
  std::ofstream(dir / "old" / "shapes.csv") << "template,sphere,x,y,z,r\ngrain,0,0,0,0,0.001\n";
  std::ofstream(dir / "old" / "bodies.csv") << "t,id,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,ke_trans,ke_rot\n0,1,0,0,0,1,0,0,0,0,0,0,0,0,0,0,zero\n";
  const auto bad = run_cordem("view " + (dir / "old").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bodies.csv:2"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace cordem
