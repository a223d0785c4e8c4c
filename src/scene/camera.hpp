// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The paper's front-view camera emulated on simulated orientations (Eq. 37-40, docs/collision-test.md "What is
// measured"): which body axis it follows and the w_Y it measures from that axis's angle frame by frame.
#pragma once

#include "core/types.hpp"

#include <vector>

namespace cordem::scene {

/// Interval between the camera frames at which the post-collision window follows each grain's front-view
/// angle (s): a 4000 frames/s camera. Half a turn between two frames would take 12,600 rad/s (grains leave a
/// collision at ~100), so the angle change unwraps frame by frame without a 2 pi or pi ambiguity.
inline constexpr double kCameraFrameInterval = 0.25e-3;

/// The body principal axis (1, 2 or 3) whose front-view angle a camera window that starts at `orientation`
/// follows: the long axis (1), as the paper measures, while its projection on the XZ plane has at least the
/// length sqrt(2/3) that the best of the three always reaches; otherwise the axis with the longest projection.
/// A short projection makes the angle ill-conditioned (docs/collision-test.md, "What is measured").
int camera_axis(const Quat& orientation);

/// w_Y as a front-view camera measures it (Eq. 39-40, w_Y = -d alpha/dt): alpha is the angle of the
/// camera_axis(frames.front()) axis in the XZ plane (from +X towards +Z), followed over the frames (the first
/// and last span `span` seconds; consecutive ones less than half a turn apart) and unwrapped frame by frame.
struct CameraSpin {
  double angular_velocity_y = 0;  // rad/s
  int axis = 1;                   // the body principal axis followed
};
CameraSpin camera_angular_velocity_y(const std::vector<Quat>& frames, double span);

}  // namespace cordem::scene
