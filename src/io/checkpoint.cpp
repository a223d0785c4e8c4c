// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "io/checkpoint.hpp"

#include <nlohmann/json.hpp>

#include <stdexcept>

namespace cordem::io {

namespace {
constexpr const char* kFormat = "cordem-checkpoint-1";
nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
Vec3 json_vec(const nlohmann::json& j) { return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()}; }
}  // namespace

nlohmann::json checkpoint_json(const Checkpoint& c) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["time"] = c.time;
  j["steps"] = c.steps;
  j["time_offset"] = c.time_offset;
  j["step_offset"] = c.step_offset;
  j["time_step"] = c.time_step;
  auto& bodies = j["bodies"] = nlohmann::json::array();
  for (const CheckpointBody& b : c.bodies) {
    const Quat& q = b.orientation;
    const auto& p = b.rotor_momentum;
    bodies.push_back({{"id", b.id},
                      {"position", vec_json(b.position)},
                      {"velocity", vec_json(b.velocity)},
                      {"orientation", {q.w(), q.x(), q.y(), q.z()}},
                      {"angular_velocity", vec_json(b.angular_velocity)},
                      {"rotor_momentum", {p[0], p[1], p[2], p[3]}},
                      {"force", vec_json(b.force)},
                      {"torque", vec_json(b.torque)}});
  }
  auto& contacts = j["contacts"] = nlohmann::json::array();
  for (const CheckpointContact& k : c.contacts)
    contacts.push_back({{"a", k.a}, {"b", k.b}, {"wall", k.wall},
                        {"history", vec_json(k.history)}, {"normal", vec_json(k.normal)},
                        {"overlap", k.overlap}, {"point", vec_json(k.point)},
                        {"fn_elastic", k.normal_elastic}, {"fn_damping", k.normal_damping},
                        {"stiffness_n", k.normal_stiffness}, {"damping_coefficient_n", k.normal_damping_coefficient},
                        {"damping_mass", k.damping_mass},
                        {"ft", vec_json(k.tangential)}, {"vrel", vec_json(k.relative_velocity)},
                        {"torque_a", vec_json(k.torque_a)}, {"torque_b", vec_json(k.torque_b)},
                        {"sliding", k.sliding}});
  return j;
}

Checkpoint parse_checkpoint(const nlohmann::json& j) {
  if (j.value("format", "") != kFormat) throw std::invalid_argument("not a cordem checkpoint");
  Checkpoint c;
  c.time = j.at("time").get<double>();
  c.steps = j.at("steps").get<std::uint64_t>();
  c.time_offset = j.at("time_offset").get<double>();
  c.step_offset = j.at("step_offset").get<std::uint64_t>();
  c.time_step = j.at("time_step").get<double>();
  for (const auto& s : j.at("bodies")) {
    CheckpointBody b;
    b.id = s.at("id").get<std::int64_t>();
    b.position = json_vec(s.at("position"));
    b.velocity = json_vec(s.at("velocity"));
    const auto& q = s.at("orientation");
    b.orientation = Quat(q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>());
    b.angular_velocity = json_vec(s.at("angular_velocity"));
    const auto& p = s.at("rotor_momentum");
    b.rotor_momentum = Eigen::Vector4d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>(), p.at(3).get<double>());
    b.force = json_vec(s.at("force"));
    b.torque = json_vec(s.at("torque"));
    c.bodies.push_back(b);
  }
  for (const auto& s : j.at("contacts")) {
    CheckpointContact k;
    k.a = s.at("a").get<std::uint32_t>();
    k.b = s.at("b").get<std::uint32_t>();
    k.wall = s.at("wall").get<std::int32_t>();
    k.history = json_vec(s.at("history"));
    k.normal = json_vec(s.at("normal"));
    k.overlap = s.at("overlap").get<double>();
    k.point = json_vec(s.at("point"));
    k.normal_elastic = s.at("fn_elastic").get<double>();
    k.normal_damping = s.at("fn_damping").get<double>();
    k.normal_stiffness = s.value("stiffness_n", 0.0);
    k.normal_damping_coefficient = s.value("damping_coefficient_n", 0.0);
    k.damping_mass = s.value("damping_mass", 0.0);
    k.tangential = json_vec(s.at("ft"));
    k.relative_velocity = json_vec(s.at("vrel"));
    k.torque_a = json_vec(s.at("torque_a"));
    k.torque_b = json_vec(s.at("torque_b"));
    k.sliding = s.at("sliding").get<bool>();
    c.contacts.push_back(k);
  }
  return c;
}

}  // namespace cordem::io
