// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Their own grain and materials: free material names in roles, the grain-grain restitution of the parameters file,
// a grain template in collide, calibrate and sweep, and every problem of the file in one message.
#include "support/run_command.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <vector>

namespace cordem::testing {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;


std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
  return text;
}

std::string paper() { return slurp(source_dir() / "data/paper/parameters.toml"); }

Json collide(const std::string& args) {
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --mode direct --json " + args);
  EXPECT_EQ(r.exit_code, 0) << args << ": " << r.err;
  return r.exit_code == 0 ? Json::parse(r.out) : Json();
}

// The default grain with every sphere 5 % smaller: another grain, whose collision differs.
fs::path smaller_grain(const fs::path& dir) {
  std::istringstream in(slurp(source_dir() / "data/grain/wedge_maize_42.csv"));
  std::string out, line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') {
      out += line + "\n";
      continue;
    }
    const auto comma = line.rfind(',');
    out += line.substr(0, comma + 1) + std::to_string(0.95 * std::stod(line.substr(comma + 1))) + "\n";
  }
  return write(dir / "grain.csv", out);
}

TEST(Materials, RenamedMaterialsInRolesGiveTheSameCollision) {
  const fs::path dir = scratch_dir("materials_renamed");
  const std::string renamed =
      "[roles]\ngrain = \"kernel\"\nplate = \"steel\"\n" + replaced(replaced(paper(), "maize", "kernel"), "galvanized_steel", "steel");
  const fs::path p = write(dir / "p.toml", renamed);
  const Json a = collide("--cor 0.45"), b = collide("--cor 0.45 --params " + p.string());
  EXPECT_EQ(a["cor"], b["cor"]);
  EXPECT_EQ(a["post"], b["post"]);
  // Without the roles the default names are missing, and the message says so.
  write(dir / "q.toml", replaced(renamed, "[roles]\ngrain = \"kernel\"\nplate = \"steel\"\n", ""));
  const auto r = run_cordem("collide --angle 60 --velocity 0.9 --cor 0.45 --params " + (dir / "q.toml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("materials.kernel: not used: the roles are grain = 'maize', plate = 'galvanized_steel'"),
            std::string::npos) << r.err;
}

TEST(Materials, CollideUsesTheFilesGrainRestitutionUnlessCorIsGiven) {
  const fs::path dir = scratch_dir("materials_restitution");
  std::string text = paper();
  text.insert(text.find("static_friction = 0.372"), "restitution = 0.45\n");
  const fs::path p = write(dir / "p.toml", text);
  const Json from_file = collide("--params " + p.string()), from_flag = collide("--cor 0.45");
  EXPECT_EQ(from_file["input"]["cor"], 0.45);
  EXPECT_EQ(from_file["input"]["cor_source"], "parameters");
  EXPECT_EQ(from_file["cor"], from_flag["cor"]);
  const auto both = run_cordem("collide --angle 60 --velocity 0.9 --mode direct --json --cor 0.3 --params " + p.string());
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_EQ(Json::parse(both.out)["input"]["cor"], 0.3);
  EXPECT_NE(both.err.find("--cor 0.3 replaces interactions.maize_maize.restitution = 0.45"), std::string::npos) << both.err;
  // The campaign refuses it: it is what the campaign calibrates.
  const auto campaign = run_cordem("calibrate --model synthetic-identity --progress none --out " + (dir / "c").string() +
                                   " --params " + p.string());
  EXPECT_EQ(campaign.exit_code, 2);
  EXPECT_NE(campaign.err.find("interactions.maize_maize.restitution: is the calibrated quantity"), std::string::npos)
      << campaign.err;
}

TEST(Materials, EveryProblemOfTheFileInOneMessage) {
  const fs::path dir = scratch_dir("materials_problems");
  std::string text = replaced(paper(), "poisson_ratio = 0.4", "poisson_ratio = 0.7");
  text = replaced(text, "static_friction = 0.549", "static_friction = -1");
  text += "\n[simulation.extra]\nfoo = 1\n";
  const fs::path p = write(dir / "p.toml", text);
  for (const std::string& command : {"collide --angle 60 --velocity 0.9 --cor 0.5 --params " + p.string(),
                                     "calibrate --model synthetic-identity --progress none --out " + (dir / "c").string() +
                                         " --params " + p.string()}) {
    const auto r = run_cordem(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.err.find(p.string() + ":36: simulation.extra: unknown key"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("materials.maize.poisson_ratio: must be in (-1, 0.5), got 0.7"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("interactions.maize_galvanized_steel.static_friction: must be >= 0, got -1"), std::string::npos)
        << r.err;
  }
}

TEST(Materials, OwnGrainTemplateInCollideCalibrateAndSweep) {
  const fs::path dir = scratch_dir("materials_template");
  const fs::path grain = smaller_grain(dir);
  const Json own = collide("--cor 0.45 --template " + grain.string()), standard = collide("--cor 0.45");
  ASSERT_TRUE(own["cor"]["energetic"].is_number());
  EXPECT_NE(own["cor"]["energetic"], standard["cor"]["energetic"]) << "another grain, another collision";

  // The sweep runs the campaign's model with the template: its collision is not the default grain's.
  const auto sweep_energetic = [&](const std::string& name, const std::string& extra) {
    write(dir / (name + ".toml"), "[sweep]\ntarget = \"collide\"\nout = \"" + (dir / name).string() +
                                      "\"\n[collide]\nvelocity = 0.9\ncor = 0.45\n" + extra + "[grid]\nangle = [60]\n");
    const auto r = run_cordem("sweep " + (dir / (name + ".toml")).string() + " --progress none");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::istringstream csv(slurp(dir / name / "sweep.csv"));
    std::string header, row;
    std::getline(csv, header);
    std::getline(csv, row);
    std::vector<std::string> names, values;
    std::stringstream h(header), v(row);
    for (std::string f; std::getline(h, f, ',');) names.push_back(f);
    for (std::string f; std::getline(v, f, ',');) values.push_back(f);
    const auto column = static_cast<std::size_t>(std::find(names.begin(), names.end(), "energetic") - names.begin());
    return column < values.size() ? values[column] : std::string();
  };
  const std::string with_template = sweep_energetic("sweep_own", "template = \"grain.csv\"\n");
  const std::string without = sweep_energetic("sweep_default", "");
  EXPECT_FALSE(with_template.empty());
  EXPECT_FALSE(without.empty());
  EXPECT_NE(with_template, without);
  EXPECT_NE(slurp(dir / "sweep_own" / "journal" / "manifest.txt").find("grain_template_sha256="), std::string::npos);

  // The campaign records the template and keys its model by it.
  const auto campaign = run_cordem("calibrate --model synthetic-identity --progress none --out " + (dir / "c").string() +
                                   " --template " + grain.string());
  ASSERT_EQ(campaign.exit_code, 0) << campaign.err;
  const Json summary = Json::parse(slurp(dir / "c" / "summary.json"));
  EXPECT_EQ(summary["inputs"]["grain_template"]["path"], grain.string());
  EXPECT_EQ(summary["inputs"]["grain_template"]["sha256"].get<std::string>().size(), 64u);
  const auto missing = run_cordem("calibrate --model synthetic-identity --progress none --out " + (dir / "d").string() +
                                  " --template " + (dir / "nope.csv").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace cordem::testing
