// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The checkpoint format "cordem-checkpoint-1": a file the World wrote before its JSON moved to io reads and
// writes back byte for byte, records round-trip, and another format or an older file without the damping
// outputs is handled as documented.
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cordem::io {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Checkpoint, FileWrittenBeforeTheMoveReadsAndWritesBackByteForByte) {
  // Nine spheres and dumbbells resting and sliding on the ground after 3000 steps (tests/integrate/world_test.cpp's
  // rolling pile), written by World::checkpoint() when it still wrote JSON itself.
  const std::string text = read_text(CORDEM_SOURCE_DIR "/tests/data/io/checkpoint_v1.json");
  ASSERT_FALSE(text.empty());
  const Checkpoint c = parse_checkpoint(nlohmann::json::parse(text));
  EXPECT_EQ(c.bodies.size(), 9u);
  EXPECT_GT(c.contacts.size(), 3u);
  EXPECT_EQ(checkpoint_json(c).dump(), text);
}

TEST(Checkpoint, RecordsRoundTripExactly) {
  Checkpoint c;
  c.time = 0.1 + 0.2;  // not a short decimal: the text must keep every bit
  c.steps = 123456789012345ull;
  c.time_offset = 1e-300;
  c.step_offset = 7;
  c.time_step = std::nextafter(1e-6, 1.0);
  CheckpointBody b;
  b.id = -42;
  b.position = Vec3(1.0 / 3.0, -2.5e-17, 1e300);
  b.orientation = Quat(0.5, -0.5, 0.5, std::sqrt(0.25));
  b.rotor_momentum = Eigen::Vector4d(1, -2, 3e-20, 4);
  b.torque = Vec3(-0.0, 0, std::numeric_limits<double>::denorm_min());
  c.bodies = {b, CheckpointBody{}};
  CheckpointContact k;
  k.a = 4000000000u;
  k.b = 3;
  k.wall = 2;
  k.history = Vec3(1e-9, -3e-9, 0);
  k.overlap = 2.0 / 7.0;
  k.damping_mass = 1.5e-4;
  k.sliding = true;
  c.contacts = {k};
  const std::string text = checkpoint_json(c).dump();
  const Checkpoint back = parse_checkpoint(nlohmann::json::parse(text));
  EXPECT_EQ(checkpoint_json(back).dump(), text);
  EXPECT_EQ(back.time, c.time);
  EXPECT_EQ(back.steps, c.steps);
  EXPECT_EQ(back.time_step, c.time_step);
  EXPECT_EQ(back.bodies[0].id, -42);
  EXPECT_EQ(back.bodies[0].position, b.position);
  EXPECT_EQ(back.bodies[0].orientation.coeffs(), b.orientation.coeffs());
  EXPECT_EQ(back.bodies[0].rotor_momentum, b.rotor_momentum);
  EXPECT_EQ(back.bodies[0].torque.z(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back.contacts[0].a, 4000000000u);
  EXPECT_EQ(back.contacts[0].wall, 2);
  EXPECT_EQ(back.contacts[0].overlap, k.overlap);
  EXPECT_TRUE(back.contacts[0].sliding);
}

TEST(Checkpoint, OlderFilesWithoutTheDampingOutputsReadAsZero) {
  auto j = nlohmann::json::parse(read_text(CORDEM_SOURCE_DIR "/tests/data/io/checkpoint_v1.json"));
  for (auto& k : j.at("contacts")) {
    k.erase("stiffness_n");
    k.erase("damping_coefficient_n");
    k.erase("damping_mass");
  }
  const Checkpoint c = parse_checkpoint(j);
  ASSERT_FALSE(c.contacts.empty());
  EXPECT_EQ(c.contacts[0].normal_stiffness, 0.0);
  EXPECT_EQ(c.contacts[0].damping_mass, 0.0);
  EXPECT_GT(c.contacts[0].normal_elastic, 0.0);
}

TEST(Checkpoint, AnotherFormatOrAMissingKeyIsRefused) {
  EXPECT_THROW(parse_checkpoint(nlohmann::json{{"format", "cordem-checkpoint-2"}}), std::invalid_argument);
  EXPECT_THROW(parse_checkpoint(nlohmann::json::object()), std::invalid_argument);
  auto j = nlohmann::json::parse(read_text(CORDEM_SOURCE_DIR "/tests/data/io/checkpoint_v1.json"));
  j.at("bodies").at(0).erase("velocity");
  EXPECT_THROW(parse_checkpoint(j), nlohmann::json::exception);
}

}  // namespace
}  // namespace cordem::io
