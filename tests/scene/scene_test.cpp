// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Scene files through `cordem simulate`: examples run, checkpoints resume exactly, bad input is refused.
#include "support/run_command.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

namespace cordem {
namespace {

using testing::run_cordem;
using testing::scratch_dir;
using testing::slurp;
using testing::source_dir;

std::string example(const std::string& name) { return (source_dir() / "examples" / name).string(); }

TEST(SimulateExamples, EveryExampleSceneRuns) {
  for (const char* name : {"two_clumps.toml", "sphere_on_plane.toml", "spheres_in_container.toml", "mesh_floor.toml"}) {
    const auto dir = scratch_dir(std::string("example_") + name);
    const auto r = run_cordem("simulate " + example(name) + " --out " + dir.string() + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    for (const char* f : {"bodies.csv", "contacts.csv", "body_properties.csv", "summary.json", "checkpoint.json"})
      EXPECT_TRUE(std::filesystem::exists(dir / f)) << name << " " << f;
  }
}

TEST(SimulateExamples, TwoClumpsCollideAndAreSampledAtTheHighRate) {
  const auto dir = scratch_dir("two_clumps_rate");
  ASSERT_EQ(run_cordem("simulate " + example("two_clumps.toml") + " --out " + dir.string() + " --quiet").exit_code, 0);
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_GT(summary["contact_rows"].get<int>(), 10);
  // 5 ms at 1e-4 s would be 51 samples; the collision window adds about one per microsecond.
  EXPECT_GT(summary["samples"].get<int>(), 500);
  std::ifstream in(dir / "bodies.csv");
  std::string line;
  std::getline(in, line);
  std::vector<double> times;
  while (std::getline(in, line)) times.push_back(std::stod(line.substr(0, line.find(','))));
  double smallest_gap = 1;
  for (std::size_t i = 1; i < times.size(); ++i)
    if (times[i] > times[i - 1]) smallest_gap = std::min(smallest_gap, times[i] - times[i - 1]);
  EXPECT_LT(smallest_gap, 2.1e-6);
}

TEST(Simulate, EnergyBudgetInTheSummaryClosesToRoundOff) {
  // Two clumps collide with friction and rolling friction: kinetic + potential + stored + dissipated + residuals,
  // from the laws' own terms (docs/energy.md), is conserved by construction up to round-off (a few ulps of the
  // energies per step over ~1e4 force evaluations: 1e-9 of the initial kinetic energy is a wide margin).
  const auto dir = scratch_dir("energy_budget");
  const auto r = run_cordem("simulate " + example("two_clumps.toml") + " --out " + dir.string() +
                            " --quiet --set simulation.energy_budget=true");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  ASSERT_TRUE(summary.contains("energy_budget"));
  const auto& e = summary["energy_budget"];
  EXPECT_TRUE(summary["settings"]["energy_budget"].get<bool>());
  const double initial_kinetic = e["initial_kinetic"].get<double>();
  ASSERT_GT(initial_kinetic, 0.0);
  EXPECT_LT(e["closure"].get<double>(), 1e-9);
  EXPECT_LT(std::abs(e["total"].get<double>() - e["initial_total"].get<double>()), 1e-9 * initial_kinetic);
  // The collision happened and dissipated: the damping took a visible share of the energy.
  EXPECT_GT(e["dissipated_normal_damping"].get<double>(), 1e-3 * initial_kinetic);
  // Without the key there is no budget (and no cost).
  const auto plain = scratch_dir("energy_budget_off");
  ASSERT_EQ(run_cordem("simulate " + example("two_clumps.toml") + " --out " + plain.string() + " --quiet").exit_code, 0);
  EXPECT_FALSE(nlohmann::json::parse(slurp(plain / "summary.json")).contains("energy_budget"));
}

TEST(Checkpoint, ResumedRunEndsBitIdenticalToTheUninterruptedRun) {
  const auto full = scratch_dir("cp_full");
  const auto half = scratch_dir("cp_half");
  const auto resumed = scratch_dir("cp_resumed");
  const std::string scene = example("two_clumps.toml");
  // The checkpoint is taken inside the collision, so contact histories must carry over too.
  ASSERT_EQ(run_cordem("simulate " + scene + " --out " + full.string() + " --quiet").exit_code, 0);
  ASSERT_EQ(run_cordem("simulate " + scene + " --out " + half.string() +
                       " --quiet --set output.checkpoint_times=[3.7e-3]").exit_code, 0);
  const auto cp = half / "checkpoint_0.0037.json";
  ASSERT_TRUE(std::filesystem::exists(cp));
  const auto cp_json = nlohmann::json::parse(slurp(cp));
  EXPECT_FALSE(cp_json["contacts"].empty()) << "checkpoint should fall inside the collision";
  const auto r = run_cordem("simulate " + scene + " --out " + resumed.string() + " --quiet --set 'initial.checkpoint=\"" +
                            cp.string() + "\"'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(slurp(full / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(resumed / "summary.json"));
  EXPECT_EQ(a["state_hash"], b["state_hash"]);
  EXPECT_EQ(a["steps"], b["steps"]);
  EXPECT_EQ(slurp(full / "checkpoint.json"), slurp(resumed / "checkpoint.json"));
}

TEST(Simulate, DampingMassRuleIsReadAndChangesAClumpCollision) {
  // two_clumps.toml collides two clumps; the old spelling effective_mass = "body" is the default rule.
  const std::string scene = example("two_clumps.toml");
  const auto hash = [&](const std::string& name, const std::string& set) {
    const auto dir = scratch_dir(name);
    const auto r = run_cordem("simulate " + scene + " --out " + dir.string() + " --quiet" + set);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(slurp(dir / "summary.json"))["state_hash"];
  };
  const auto base = hash("damping_default", "");
  EXPECT_EQ(hash("damping_edem", " --set 'contact.damping_mass=\"edem\"'"), base);
  EXPECT_EQ(hash("damping_body", " --set 'contact.effective_mass=\"body\"'"), base);
  EXPECT_NE(hash("damping_shared", " --set 'contact.damping_mass=\"contact-point-shared\"'"), base);
}

TEST(Simulate, ThreadCountDoesNotChangeTheResult) {
  const auto one = scratch_dir("threads_1"), two = scratch_dir("threads_2");
  const std::string scene = example("spheres_in_container.toml");
  ASSERT_EQ(run_cordem("simulate " + scene + " --out " + one.string() + " --quiet --set simulation.threads=1").exit_code, 0);
  ASSERT_EQ(run_cordem("simulate " + scene + " --out " + two.string() + " --quiet --set simulation.threads=2").exit_code, 0);
  EXPECT_EQ(slurp(one / "bodies.csv"), slurp(two / "bodies.csv"));
}

// ---- Bad input: one line `file:line: key: message`, exit 2, no output folder ----------------------------------
struct BadCase {
  const char* name;
  std::string scene;     // replaces the base scene when not empty
  std::string set;       // --set override applied to the base scene
  std::string expected;  // substring of the message
};

const char* kBase = R"([simulation]
duration = 1e-4
time_step = 1e-7
[materials.m]
density = 1000.0
poisson_ratio = 0.3
shear_modulus = 1e8
[[interactions]]
materials = ["m", "m"]
restitution = 0.5
static_friction = 0.3
[[bodies]]
radius = 0.001
material = "m"
position = [0.0, 0.0, 0.0]
)";

class BadScene : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScene, IsRefusedWithFileLineKeyAndExitStatus2) {
  const BadCase& c = GetParam();
  const auto dir = scratch_dir(std::string("bad_") + c.name);
  const auto scene_path = dir / "scene.toml";
  std::ofstream(scene_path) << (c.scene.empty() ? std::string(kBase) : c.scene);
  const auto out = dir / "out";
  const auto r = run_cordem("simulate " + scene_path.string() + " --out " + out.string() +
                            (c.set.empty() ? "" : " --set '" + c.set + "'"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

INSTANTIATE_TEST_SUITE_P(
    Classes, BadScene,
    ::testing::Values(
        BadCase{"malformed", "[simulation\nduration = 1", "", "scene.toml:1:"},
        BadCase{"unknown_key", std::string(kBase) + "colour = \"red\"\n", "", "scene.toml:16: bodies.0.colour: unknown key"},
        BadCase{"missing_key", "", "materials.m.density=\"x\"", "materials.m.density: expected a number"},
        BadCase{"negative_radius", "", "bodies.0.radius=-0.001", "bodies.0.radius: must be positive"},
        BadCase{"poisson", "", "materials.m.poisson_ratio=0.5", "materials.m.poisson_ratio: must lie in (-1, 0.5)"},
        BadCase{"restitution", "", "interactions.0.restitution=1.2", "interactions.0.restitution: must lie in [0, 1]"},
        BadCase{"nan", "", "materials.m.shear_modulus=nan", "materials.m.shear_modulus: must be finite"},
        BadCase{"time_step", "", "simulation.time_step=1e-3", "above the Rayleigh time step"},
        BadCase{"endless_run", "", "simulation.time_step=1e-300", "simulation.time_step: a duration of 0.0001 s in steps of 1e-300 s"},
        BadCase{"endless_run_fraction", std::string(kBase).replace(std::string(kBase).find("time_step = 1e-7"), 16,
                                                                   "time_step_fraction = 1e-300"),
                "", "simulation.time_step_fraction: a duration"},
        BadCase{"no_interaction", std::string(kBase) + "[materials.w]\ndensity = 1.0\npoisson_ratio = 0.3\nshear_modulus = 1.0\n"
                "[[walls]]\ntype = \"plane\"\nmaterial = \"w\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n",
                "", "no interaction for materials 'm' and 'w'"},
        BadCase{"not_stl", std::string(kBase) + "[[walls]]\ntype = \"mesh\"\nmaterial = \"m\"\nfile = \"scene.toml\"\n", "",
                "scene.toml"},
        BadCase{"missing_required", std::string(kBase).replace(std::string(kBase).find("duration = 1e-4\n"), 16, ""), "",
                "simulation.duration: missing required number"},
        // A sphere 2.2e117 mm out used to make the union's mass properties take seconds; it is refused before any
        // quadrature (geometry::union_of_spheres checks the span first).
        BadCase{"far_template_sphere",
                std::string(kBase) + "[templates.t]\nlength_unit = 1e-3\nspheres = [[0.0, 0.0, 0.0, 2.5], "
                                     "[3.0, 0.0, 0.0, 2.2], [2.2e117, 2.4, 0.0, 1.9]]\n[[bodies]]\ntemplate = \"t\"\n"
                                     "material = \"m\"\nposition = [0.0, 0.0, 0.05]\n",
                "", "templates.t.spheres: sphere centres span 2.2e+114 but the smallest radius is 0.0019: more than 1e+06 radii apart"},
        BadCase{"damping_mass", std::string(kBase) + "[contact]\ndamping_mass = \"clump\"\n", "",
                "contact.damping_mass: unknown value 'clump' (allowed: edem, contact-point"},
        BadCase{"damping_mass_twice",
                std::string(kBase) + "[contact]\ndamping_mass = \"element\"\neffective_mass = \"body\"\n", "",
                "contact.effective_mass: give damping_mass or effective_mass, not both"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace cordem
