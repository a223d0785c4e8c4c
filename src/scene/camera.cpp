// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace cordem::scene {

namespace {

// Angle in the front view (XZ plane, from +X towards +Z) of body principal axis `axis` (1, 2 or 3).
double front_view_angle(const Quat& q, int axis) {
  const Vec3 e = q.normalized().toRotationMatrix().col(axis - 1);
  return std::atan2(e.z(), e.x());
}

}  // namespace

int camera_axis(const Quat& orientation) {
  const Mat3 r = orientation.normalized().toRotationMatrix();
  // The squared XZ projections of the three axes add up to 2 (their Y components to 1), so the longest is at
  // least sqrt(2/3) long: the long axis is kept whenever it does as well as that guarantee, and the paper's
  // measurement is changed only where it would be ill-conditioned. Always taking the longest would switch
  // between the long axis and the face normal from one repeat to the next when both lie near the XZ plane.
  const auto projection = [&](int k) { return std::hypot(r(0, k), r(2, k)); };
  if (projection(0) >= std::sqrt(2.0 / 3.0) * (1.0 - 1e-12)) return 1;
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (projection(k) > projection(best)) best = k;
  return best + 1;
}

CameraSpin camera_angular_velocity_y(const std::vector<Quat>& frames, double span) {
  if (frames.size() < 2 || !(span > 0))
    throw std::invalid_argument("camera_angular_velocity_y: needs two frames or more over a positive span");
  CameraSpin spin;
  spin.axis = camera_axis(frames.front());
  double turned = 0;
  double previous = front_view_angle(frames.front(), spin.axis);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const double now = front_view_angle(frames[k], spin.axis);
    turned += std::remainder(now - previous, 2.0 * kPi);  // frames less than half a turn apart
    previous = now;
  }
  // alpha grows from +X towards +Z, which is a rotation about -Y.
  spin.angular_velocity_y = -turned / span;
  return spin;
}

}  // namespace cordem::scene
