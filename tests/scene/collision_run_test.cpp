// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The paper's collision test: the rig reaches the requested impact, mirrored grains stay mirror images,
// a clump leaves a plate at the sliding speed, `cordem collide` reports every documented key, and its export is
// the format `cordem simulate` writes.
#include "calibrate/inputs.hpp"
#include "core/error.hpp"
#include "io/csv.hpp"
#include "scene/collision_config.hpp"
#include "scene/collision_run.hpp"
#include "scene/rig_solver.hpp"
#include "support/run_command.hpp"
#include "support/world_builder.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

namespace cordem {
namespace {

scene::CollisionTestConfig paper_config(double angle, double velocity) {
  scene::CollisionTestConfig c;
  const auto params = calibrate::read_parameters_file("");
  c.materials = scene::read_collision_materials(params.content, params.path);
  c.grain = scene::default_grain();
  c.impact_angle_deg = angle;
  c.impact_velocity = velocity;
  return c;
}

// The rig at 60 deg, 0.9 m/s with a and beta given (no rig search).
scene::CollisionTestConfig fixed_rig_config() {
  auto c = paper_config(60, 0.9);
  c.mode = scene::CollisionMode::rig;  // direct is the default
  c.rig.a = 0.03;
  c.rig.beta_deg = 50;
  c.rig_solved = true;
  return c;
}

TEST(CollisionRig, ReachesEveryPaperConditionWithin2PercentAnd1Degree) {
  for (const auto& cond : calibrate::parse_conditions(calibrate::read_conditions_file(""))) {
    auto c = paper_config(cond.impact_angle_deg, cond.impact_velocity_m_s);
    c.rig = scene::solve_rig(c);
    c.rig_solved = true;
    const auto a = scene::run_approach(c);
    EXPECT_NEAR(a.impact.velocity, cond.impact_velocity_m_s, 0.02 * cond.impact_velocity_m_s) << cond.impact_angle_deg;
    EXPECT_NEAR(a.impact.angle_deg, cond.impact_angle_deg, 1.0) << cond.impact_velocity_m_s;
  }
}

TEST(CollisionRig, UnperturbedGrainsAreMirrorImagesBeforeContact) {
  const auto c = fixed_rig_config();
  const auto a = scene::run_approach(c);
  const auto& b = a.state.bodies;
  const Vec3 m(-1, 1, 1);
  // The mirrored grain sums its sphere forces in another order, and tipping over the plate's edge amplifies
  // that round-off: to ~1e-6 relative in the spin, less in the velocities (4e-8 relative seen), least in the
  // positions. Any of it is far below the 1e-3 to which a COR is read, which is what lets the rig search
  // run one grain and mirror it.
  EXPECT_LT((b.position[1] - m.cwiseProduct(b.position[0])).norm(), 1e-9);
  const double speed = b.velocity[0].norm();
  EXPECT_LT((b.velocity[1] - m.cwiseProduct(b.velocity[0])).norm(), 1e-6 * speed);
  // Angular velocity is a pseudo-vector: its mirror image is -M w.
  EXPECT_LT((b.angular_velocity[1] + m.cwiseProduct(b.angular_velocity[0])).norm(), 1e-5 * (1 + b.angular_velocity[0].norm()));
  EXPECT_GT(a.impact.velocity, 0.3);
  EXPECT_NEAR(a.impact.v1.x(), -a.impact.v2.x(), 1e-6 * speed);
}

TEST(CollisionRig, FlatClumpLeavesAnInclinedPlateAtTheSlidingSpeed) {
  const double beta = 45 * kPi / 180, mu = 0.549, a = 0.04, g = 9.81, r = 0.002;
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  const auto steel = testing::make_material(2 * 8.1e10 * 1.28, 0.28, 7850, "steel");
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.003, 0, 0), Vec3(0.0015, 0.0026, 0)}, {r, r, r});
  auto world = testing::make_world({maize, steel}, {0.613, mu, 0.0}, {shape},
                                   0.05 * body::rayleigh_time_step(r, maize), Vec3(0, 0, -g));
  const Vec3 down(std::cos(beta), 0, -std::sin(beta)), n(std::sin(beta), 0, std::cos(beta));
  Mat3 axes;
  axes.col(0) = down, axes.col(1) = n.cross(down), axes.col(2) = n;
  const double length = 0.1;
  body::Wall plate;
  plate.material = 1;
  plate.geometry = body::SolidBoxWall{-0.5 * length * down - 0.006 * n, Quat(axes), Vec3(0.5 * length, 0.03, 0.006)};
  world.add_wall(plate);
  // Body frame of the clump: its plane is the principal 1-2 plane, so axis 3 is the plate normal.
  const Quat q(axes);
  world.add_body(0, 0, -a * down + r * n, Vec3::Zero(), q, Vec3::Zero(), 0);
  world.initialize();
  const double start = world.bodies().position[0].dot(down);
  while (world.bodies().position[0].dot(down) - start < a && world.time() < 1.0) world.step();
  const double travelled = world.bodies().position[0].dot(down) - start;
  const double expected = std::sqrt(2 * g * travelled * (std::sin(beta) - mu * std::cos(beta)));
  EXPECT_NEAR(world.bodies().velocity[0].norm(), expected, 0.01 * expected);
}

// Everything a run hands to the campaign and the report, compared bit for bit.
void expect_bitwise_equal(const scene::CollisionTestResult& a, const scene::CollisionTestResult& b,
                          bool same_steps_taken = true) {
  const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  const auto same_vec = [&](const Vec3& x, const Vec3& y) { return same(x.x(), y.x()) && same(x.y(), y.y()) && same(x.z(), y.z()); };
  EXPECT_TRUE(same(a.collision.cor.energetic, b.collision.cor.energetic)) << a.collision.cor.energetic << " " << b.collision.cor.energetic;
  EXPECT_TRUE(same(a.collision.cor.kinematic, b.collision.cor.kinematic));
  EXPECT_TRUE(same(a.collision.cor.kinetic, b.collision.cor.kinetic));
  EXPECT_TRUE(same_vec(a.post_v1, b.post_v1) && same_vec(a.post_v2, b.post_v2));
  EXPECT_TRUE(same_vec(a.post_w1, b.post_w1) && same_vec(a.post_w2, b.post_w2));
  EXPECT_TRUE(same(a.impact.velocity, b.impact.velocity) && same(a.impact.angle_deg, b.impact.angle_deg));
  EXPECT_EQ(a.max_pairs, b.max_pairs);
  EXPECT_TRUE(same(a.mean_pairs, b.mean_pairs) && same(a.damping_scale_k, b.damping_scale_k));
  if (same_steps_taken) {
    EXPECT_EQ(a.steps, b.steps);
  }
  ASSERT_EQ(a.record.samples.size(), b.record.samples.size());
  for (std::size_t i = 0; i < a.record.samples.size(); ++i) {
    const auto &sa = a.record.samples[i], &sb = b.record.samples[i];
    ASSERT_TRUE(same(sa.time, sb.time)) << i;
    for (int k = 0; k < 2; ++k) {
      ASSERT_TRUE(same_vec(sa.body[k].position, sb.body[k].position)) << "sample " << i;
      ASSERT_TRUE(same_vec(sa.body[k].angular_velocity, sb.body[k].angular_velocity)) << "sample " << i;
    }
    ASSERT_EQ(sa.contacts.size(), sb.contacts.size()) << i;
    for (std::size_t c = 0; c < sa.contacts.size(); ++c)
      ASSERT_TRUE(same(sa.contacts[c].normal_force, sb.contacts[c].normal_force)) << "sample " << i;
  }
}

// The approach is run once with one input COR and reused for others: each reuse equals a run in one world from
// start to end with that COR.
void expect_reuse_equals_full_run(scene::CollisionTestConfig c) {
  c.perturb = true;
  c.seed = 7;
  c.input_cor = 0.5;
  const scene::Approach approach = scene::run_approach(c);
  for (double e : {0.2, 0.7}) {
    c.input_cor = e;
    expect_bitwise_equal(scene::run_collision(c, approach), scene::run_collision_unsplit(c));
  }
}

TEST(ApproachReuse, DirectModeEqualsAFullRunBitForBit) {
  auto c = paper_config(45, 1.2);
  c.mode = scene::CollisionMode::direct;
  expect_reuse_equals_full_run(c);
}

TEST(ApproachReuse, RigModeEqualsAFullRunBitForBit) { expect_reuse_equals_full_run(fixed_rig_config()); }

TEST(ApproachReuse, FastForwardGivesTheSameRigCollisionInFewerSteps) {
  auto c = fixed_rig_config();
  const auto on = scene::run_collision_test(c);
  c.fast_forward = false;
  const auto off = scene::run_collision_test(c);
  EXPECT_LT(on.steps, off.steps);
  expect_bitwise_equal(on, off, false);
}

TEST(CollideCommand, JsonHasEveryDocumentedKey) {
  const auto r = testing::run_cordem("collide --angle 60 --velocity 0.9 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"/impact/velocity_m_s", "/impact/angle_deg", "/cor/energetic", "/cor/energetic_direct_work",
                          "/cor/kinematic", "/cor/kinematic_centroid", "/cor/kinetic", "/contact/duration_s",
                          "/contact/compression_s", "/contact/peak_normal_force_N", "/post/grain1/v", "/post/grain1/w",
                          "/post/grain2/v", "/post/grain2/w", "/run/simulated_s", "/run/steps", "/run/wall_s",
                          "/contact/pairs_max", "/contact/pairs_mean", "/contact/damping_scale_k", "/input/damping",
                          "/post/grain1/camera_axis", "/post/grain2/camera_axis", "/cor/energetic_note",
                          "/analysis/cor/energetic_note", "/analysis/cor/notes"})
    EXPECT_TRUE(j.contains(nlohmann::json::json_pointer(key))) << key;
  for (const char* grain : {"grain1", "grain2"}) {
    const int axis = j["post"][grain]["camera_axis"].get<int>();
    EXPECT_TRUE(axis >= 1 && axis <= 3) << grain;
  }
  // The energetic COR has a value, or the reason why not beside it.
  EXPECT_EQ(j["cor"]["energetic"].is_null(), !j["cor"]["energetic_note"].is_null());
  EXPECT_NEAR(j["impact"]["velocity_m_s"].get<double>(), 0.9, 0.018);
  EXPECT_NEAR(j["impact"]["angle_deg"].get<double>(), 60, 1.0);
  EXPECT_EQ(j["post"]["grain1"]["v"].size(), 3u);
  EXPECT_GT(j["contact"]["duration_s"].get<double>(), 0.0);
}

TEST(CollideCommand, RepeatsReportMeanAndSd) {
  const auto r = testing::run_cordem("collide --angle 60 --velocity 0.9 --mode direct --repeats 3 --cor 0.6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["cor"]["energetic"].contains("mean"));
  EXPECT_GT(j["cor"]["energetic"]["sd"].get<double>(), 0.0);  // perturbed poses differ
  EXPECT_EQ(j["post"]["grain1"]["v"]["mean"].size(), 3u);
  // One camera axis and one energetic note per repeat; the mean is over the repeats that have a value.
  EXPECT_EQ(j["post"]["grain1"]["camera_axis"].size(), 3u);
  ASSERT_EQ(j["cor"]["energetic_note"].size(), 3u);
  int noted = 0;
  for (const auto& n : j["cor"]["energetic_note"]) noted += !n.is_null();
  EXPECT_EQ(j["cor"]["energetic"]["valid"].get<int>(), 3 - noted);
}

TEST(CollideCommand, BadInputIsRefusedWithExitStatus2) {
  const std::pair<const char*, const char*> cases[] = {
      {"--angle 0 --velocity 0.9", "--angle"},
      {"--angle 90 --velocity 0.9", "--angle"},
      {"--angle 60 --velocity -1", "--velocity"},
      {"--angle 60 --velocity 0.9 --template /nonexistent/t.csv", "/nonexistent/t.csv"},
      {"--angle 70 --velocity 0.9", "--cor"},  // not in the built-in table, so --cor is required
      {"--angle 60 --velocity 0.9 --mode rig --b 20", "cannot be reached"},
      {"--angle 60 --velocity 0.9 --damping clump", "--damping"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = testing::run_cordem(std::string("collide ") + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << ": " << r.err;
  }
}

// The bounding-sphere radius of each template in a folder's shapes.csv: max |x| + r over its spheres, computed
// here from the file, apart from the writers' own value.
std::map<std::string, double> bounding_radii(const std::filesystem::path& shapes_csv) {
  const auto t = io::CsvTable::read(shapes_csv);
  std::map<std::string, double> radius;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    const Vec3 x(t.number(i, t.column("x")), t.number(i, t.column("y")), t.number(i, t.column("z")));
    double& r = radius[t.cell(i, t.column("template"))];
    r = std::max(r, x.norm() + t.number(i, t.column("r")));
  }
  return radius;
}

std::string first_line(const std::filesystem::path& p) {
  const std::string text = testing::slurp(p);
  return text.substr(0, text.find('\n'));
}

TEST(CollisionExport, IsTheFormatOfASimulationFolderWithTheGrainsBoundingRadius) {
  const auto dir = testing::scratch_dir("CollisionExport");
  const auto collide =
      testing::run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --out " + (dir / "collide").string());
  ASSERT_EQ(collide.exit_code, 0) << collide.err;
  const auto scene = testing::source_dir() / "examples" / "two_clumps.toml";
  const auto simulate = testing::run_cordem("simulate " + scene.string() + " --out " + (dir / "simulate").string());
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  for (const char* f : {"body_properties.csv", "bodies.csv", "contacts.csv", "shapes.csv"})
    EXPECT_EQ(first_line(dir / "collide" / f), first_line(dir / "simulate" / f)) << f;
  // Both folders give every body its template's bounding radius. Round-trip printing keeps every bit of the sphere
  // centres and radii, so the only difference allowed is the rounding of the norm: 4 ulp relative.
  for (const char* run : {"collide", "simulate"}) {
    const auto radius = bounding_radii(dir / run / "shapes.csv");
    const auto props = io::CsvTable::read(dir / run / "body_properties.csv");
    ASSERT_GT(props.rows(), 0u) << run;
    for (std::size_t i = 0; i < props.rows(); ++i) {
      const std::string& shape = props.cell(i, props.column("template"));
      ASSERT_EQ(radius.count(shape), 1u) << run << ": " << shape;
      EXPECT_GT(radius.at(shape), 0.0) << run;
      EXPECT_NEAR(props.number(i, props.column("radius_bound")), radius.at(shape), 4 * 0x1p-52 * radius.at(shape))
          << run << ": " << shape;
    }
  }
  // `cordem analyze` of the export finds the COR the collision test found in memory: the export holds every bit
  // of the sampled states and contacts, so the analyser sees the same record.
  const auto analyze = testing::run_cordem("analyze " + (dir / "collide").string() + " --json");
  ASSERT_EQ(analyze.exit_code, 0) << analyze.err;
  const auto from_file = nlohmann::json::parse(analyze.out).at("collisions").at(0).at("cor");
  const auto in_memory = nlohmann::json::parse(testing::slurp(dir / "collide" / "collide.json")).at("cor");
  for (const char* cor : {"energetic", "energetic_direct_work", "kinematic", "kinetic"})
    EXPECT_EQ(from_file.at(cor).get<double>(), in_memory.at(cor).get<double>()) << cor;
}

TEST(CollisionMaterials, AStepThatWouldNeverFinishIsAnInputError) {
  // 1e-300 s is positive and below the Rayleigh step, but a collision test at it would never end.
  const auto params = calibrate::read_parameters_file("");
  std::string text = params.content;
  const auto at = text.find("time_step = 9.19e-7");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen("time_step = 9.19e-7"), "time_step = 1e-300");
  try {
    scene::read_collision_materials(text, "p.toml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "simulation.time_step");
    EXPECT_NE(e.message().find("Rayleigh"), std::string::npos) << e.message();
  }
  // The paper's 5 % of the Rayleigh step, and 1 %, are accepted.
  EXPECT_NO_THROW(scene::read_collision_materials(params.content, "p.toml"));
  text.replace(at, std::strlen("time_step = 1e-300"), "time_step = 1.8e-7");
  EXPECT_NO_THROW(scene::read_collision_materials(text, "p.toml"));
}

}  // namespace
}  // namespace cordem
