// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The camera's w_Y (Eq. 39-40) against rotations known in closed form and torque-free flight of a grain.
#include "scene/camera.hpp"
#include "scene/collision_config.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cordem {
namespace {

constexpr double kWindow = 2e-3;  // the default post-collision window (s)

// Orientations of a body turning at constant space-frame angular velocity w from q0, at the camera's frames.
std::vector<Quat> rotating_frames(const Quat& q0, const Vec3& w, double window = kWindow) {
  std::vector<Quat> frames;
  const int n = static_cast<int>(std::round(window / scene::kCameraFrameInterval));
  for (int k = 0; k <= n; ++k) {
    const double t = k * scene::kCameraFrameInterval;
    frames.push_back(Quat(Eigen::AngleAxisd(w.norm() * t, w.normalized())) * q0);
  }
  return frames;
}

// Front-view angle of the body's long axis, as the camera measured it before issue 14.
double long_axis_angle(const Quat& q) {
  const Vec3 e1 = q * Vec3::UnitX();
  return std::atan2(e1.z(), e1.x());
}

// Body axis 1 (the long axis) along +Y, axes 2 and 3 in the XZ plane.
const Quat kLongAxisAlongY = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
// Long axis in the XZ plane, 60 deg below +X (the mirrored rig's tip-to-tip attitude), axis 2 along Y.
const Quat kLongAxisInFrontView = Quat(Eigen::AngleAxisd(kPi / 3, Vec3::UnitY()));

TEST(Camera, RotationAboutYWithTheLongAxisAlongYGivesTheRate) {
  // Every body axis in the XZ plane turns at exactly w about Y; the long axis, along Y, shows nothing.
  const auto spin = scene::camera_angular_velocity_y(rotating_frames(kLongAxisAlongY, Vec3(0, 77, 0)), kWindow);
  EXPECT_NE(spin.axis, 1);
  EXPECT_NEAR(spin.angular_velocity_y, 77.0, 1e-9 * 77.0);
}

TEST(Camera, GrainSpinningAboutItsLongAxisAlongYInFreeFlightGivesItsAngularVelocity) {
  // Torque-free rotation about a principal axis is steady, so the camera must see the body's own w_Y.
  const auto grain = scene::default_grain();
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  auto world = testing::make_world({maize}, {0.5, 0.372, 0.0}, {*grain}, 9.19e-7, Vec3(0, 0, -9.81));
  const double rate = 77.0;
  world.add_body(0, 0, Vec3::Zero(), Vec3(0.3, 0, -1.2), kLongAxisAlongY, Vec3(0, rate, 0), 1);
  world.initialize();
  std::vector<Quat> frames{world.bodies().orientation[0]};
  const double t0 = world.time();
  for (int k = 1; k <= 8; ++k) {
    world.run_until(t0 + k * scene::kCameraFrameInterval);
    frames.push_back(world.bodies().orientation[0]);
  }
  const double w_y = world.bodies().angular_velocity[0].y();
  ASSERT_NEAR(w_y, rate, 1e-9 * rate);  // steady, as torque-free rotation about a principal axis is
  const auto spin = scene::camera_angular_velocity_y(frames, world.time() - t0);
  EXPECT_NE(spin.axis, 1);
  EXPECT_NEAR(spin.angular_velocity_y, w_y, 1e-6 * rate);
}

TEST(Camera, LongAxisInTheFrontViewGivesWhatTheEndToEndAngleGave) {
  // A general rotation, not only about Y: the long axis is followed as before, frame by frame.
  for (const Vec3& w : {Vec3(0, -40, 0), Vec3(3, -40, 5), Vec3(-20, 60, 12)}) {
    const auto frames = rotating_frames(kLongAxisInFrontView, w);
    const auto spin = scene::camera_angular_velocity_y(frames, kWindow);
    const double before = -std::remainder(long_axis_angle(frames.back()) - long_axis_angle(frames.front()), 2 * kPi) / kWindow;
    EXPECT_EQ(spin.axis, 1) << w.transpose();
    EXPECT_NEAR(spin.angular_velocity_y, before, 1e-12 * std::abs(before)) << w.transpose();
    if (w.x() == 0 && w.z() == 0) {
      EXPECT_NEAR(spin.angular_velocity_y, w.y(), 1e-12 * std::abs(w.y()));
    }
  }
}

TEST(Camera, MoreThanHalfATurnOverTheWindowIsCountedInFull) {
  // 2000 rad/s turns 4 rad in 2 ms: the end-to-end angle alone would be wrapped into (-pi, pi].
  const auto frames = rotating_frames(kLongAxisInFrontView, Vec3(0, 2000, 0));
  EXPECT_NEAR(scene::camera_angular_velocity_y(frames, kWindow).angular_velocity_y, 2000.0, 1e-9 * 2000.0);
}

TEST(Camera, LongAxisIsFollowedUnlessItsFrontViewIsShort) {
  EXPECT_EQ(scene::camera_axis(kLongAxisInFrontView), 1);
  // 30 deg out of the XZ plane: projection cos 30 = 0.866 > sqrt(2/3) = 0.816, still the long axis.
  EXPECT_EQ(scene::camera_axis(Quat(Eigen::AngleAxisd(kPi / 6, Vec3::UnitZ()))), 1);
  // 40 deg out: 0.766, so the axis with the longest projection: axis 3, which a turn about Z leaves along Z.
  EXPECT_EQ(scene::camera_axis(Quat(Eigen::AngleAxisd(40 * kPi / 180, Vec3::UnitZ()))), 3);
  // Long axis along Y and axis 3 tilted towards Y: axis 2 has the longer projection.
  const Quat q = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitX())) * kLongAxisAlongY;
  EXPECT_EQ(scene::camera_axis(q), 2);
}

TEST(Camera, FewerThanTwoFramesAreRefused) {
  EXPECT_THROW(scene::camera_angular_velocity_y({Quat::Identity()}, 1e-3), std::invalid_argument);
  EXPECT_THROW(scene::camera_angular_velocity_y({Quat::Identity(), Quat::Identity()}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace cordem
