// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Rigid-body and multi-sphere physics: rolling friction (V11), torque-free rotation (V13), clump contact
// bookkeeping (V14), conservation laws and inclines against closed-form answers.
#include "body/material.hpp"
#include "integrate/rotation.hpp"
#include "integrate/sphere_steps.hpp"
#include "support/world_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace cordem {
namespace {

using testing::make_material;

// ---- V11 -------------------------------------------------------------------------------------------------------
TEST(RollingFrictionV11, StoppingTimeAndDistanceMatchConstantTorque) {
  const double r = 0.01, g = 9.81, v0 = 0.5;
  const auto m = make_material(1.0e8, 0.3, 2500);
  auto world = testing::make_world({m, testing::rigid_material(0.3)}, {0.5, 0.5, 0.01}, {testing::sphere_shape(r)},
                                   0.05 * body::rayleigh_time_step(r, m), Vec3(0, 0, -g));
  testing::add_ground(world, 1);
  const double mass = m.density * 4.0 / 3.0 * kPi * r * r * r;
  const double e_star = m.youngs_modulus() / (1 - m.poisson_ratio * m.poisson_ratio);
  const double delta0 = std::pow(mass * g / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  world.add_body(0, 0, Vec3(0, 0, r - delta0), Vec3(v0, 0, 0), Quat::Identity(), Vec3(0, v0 / r, 0), 0);
  world.initialize();
  double t_stop = -1;
  while (world.time() < 10.0) {
    world.step();
    if (world.bodies().velocity[0].x() <= 0) {
      t_stop = world.time();
      break;
    }
  }
  const double decel = 5.0 / 7.0 * 0.01 * g;
  EXPECT_NEAR(t_stop, v0 / decel, 0.005 * v0 / decel);
  const double s = 7 * v0 * v0 / (10 * 0.01 * g);
  EXPECT_NEAR(world.bodies().position[0].x(), s, 0.005 * s);
}

// ---- V13 -------------------------------------------------------------------------------------------------------
TEST(TorqueFreeTopV13, NoSquishFollowsTheExactSolution) {
  using namespace integrate;
  const Vec3 inertia(1, 1, 2);
  Quat4 q(1, 0, 0, 0);
  Quat4 p = no_squish_momentum(q, inertia.cwiseProduct(Vec3(1, 0, 1)));
  const double dt = 1e-3;
  for (int s = 0; s < 6283; ++s) no_squish_free_rotation(q, p, inertia, dt), q.normalize();
  const double t = 6283 * dt;
  const Vec3 lhat = Vec3(1, 0, 2).normalized();
  const Quat exact = Quat(Eigen::AngleAxisd(std::sqrt(5.0) * t, lhat)) * Quat(Eigen::AngleAxisd(-t, Vec3::UnitZ()));
  const double sign = to_quat4(exact).dot(q) < 0 ? -1.0 : 1.0;
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(sign * q[k], to_quat4(exact)[k], 1e-5);
  const Vec3 wb = no_squish_body_momentum(q, p).cwiseQuotient(inertia);
  EXPECT_NEAR(wb.x(), std::cos(t), 1e-5);
  EXPECT_NEAR(wb.y(), std::sin(t), 1e-5);
  EXPECT_NEAR(wb.z(), 1.0, 1e-5);
  EXPECT_NEAR(0.5 * wb.dot(inertia.cwiseProduct(wb)), 1.5, 1.5e-8);
  const Vec3 l_space = to_quat(q) * inertia.cwiseProduct(wb);
  EXPECT_NEAR(l_space.norm(), std::sqrt(5.0), 1e-10 * std::sqrt(5.0));
}

TEST(TorqueFreeTopV13, RichardsonFollowsTheExactSolution) {
  using namespace integrate;
  const Vec3 inertia(1, 1, 2);
  Quat q = Quat::Identity();
  const Vec3 l(1, 0, 2);
  const double dt = 1e-3;
  for (int s = 0; s < 6283; ++s) q = richardson_rotate(q, l, inertia, dt);
  const double t = 6283 * dt;
  const Quat exact = Quat(Eigen::AngleAxisd(std::sqrt(5.0) * t, l.normalized())) * Quat(Eigen::AngleAxisd(-t, Vec3::UnitZ()));
  EXPECT_GT(std::abs(exact.dot(q)), 1 - 1e-9);
  const Vec3 wb = q.conjugate() * angular_velocity_from_momentum(q, l, inertia);
  EXPECT_NEAR(wb.y(), std::sin(t), 1e-5);
  EXPECT_NEAR(0.5 * wb.dot(inertia.cwiseProduct(wb)), 1.5, 1.5e-6);
}

// An asymmetric three-sphere clump, free of forces, in the World: energy and |L| conserved.
TEST(TorqueFreeClump, KeepsEnergyAndAngularMomentumOver1e5Steps) {
  const auto m = make_material(1e7, 0.3, 1000);
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.004, 0.001, 0), Vec3(-0.001, 0.003, 0.002)},
                                    {0.002, 0.0015, 0.001});
  auto world = testing::make_world({m}, {0.5, 0.5, 0.0}, {shape}, 1e-5);
  world.add_body(0, 0, Vec3::Zero(), Vec3::Zero(), Quat::Identity(), Vec3(30, -50, 80), 0);
  world.initialize();
  const double e0 = world.bodies().rotational_energy(0);
  const double l0 = world.bodies().angular_momentum(0).norm();
  for (int s = 0; s < 100000; ++s) world.step();
  EXPECT_NEAR(world.bodies().rotational_energy(0), e0, 1e-6 * e0);
  EXPECT_NEAR(world.bodies().angular_momentum(0).norm(), l0, 1e-6 * l0);
}

// ---- V14 -------------------------------------------------------------------------------------------------------
double dumbbell_rebound(double e, bool clump_mass) {
  const double r = 0.005;
  const auto m = make_material(1e9, 0.3, 2500);
  contact::ContactOptions opt;
  opt.damping_mass = clump_mass ? contact::DampingMass::edem : contact::DampingMass::sphere_share;
  auto shape = testing::clump_shape({Vec3(-1.5 * r, 0, 0), Vec3(1.5 * r, 0, 0)}, {r, r});
  auto world = testing::make_world({m, testing::rigid_material(0.3)}, {e, 0.0, 0.0}, {shape},
                                   0.002 * body::rayleigh_time_step(r, m), Vec3::Zero(), opt);
  testing::add_ground(world, 1);
  world.add_body(0, 0, Vec3(0, 0, r), Vec3(0, 0, -1.0), Quat::Identity(), Vec3::Zero(), 0);
  world.initialize();
  testing::run_impact(world);
  return world.bodies().velocity[0].z();
}

TEST(DumbbellV14, EveryElementContactUsesTheClumpMass) {
  const double inputs[] = {0.2, 0.5, 0.8, 0.9};
  const double with_clump_mass[] = {0.0705, 0.3660, 0.7288, 0.8615};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(dumbbell_rebound(inputs[i], true), with_clump_mass[i], 0.003);
    EXPECT_NEAR(dumbbell_rebound(inputs[i], false), inputs[i], 0.003);
  }
}

// ---- Conservation in a clump-clump collision -----------------------------------------------------------------------
struct ClumpCollision {
  Vec3 p0, p1, l0, l1;
  double e0, e1;
};

ClumpCollision collide_clumps(double e, double mu, double mu_r) {
  const auto m = make_material(1e8, 0.3, 1200);
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.003, 0.001, 0), Vec3(-0.001, 0.0025, 0.0015)},
                                    {0.002, 0.0018, 0.0015});
  auto world = testing::make_world({m}, {e, mu, mu_r}, {shape}, 0.02 * body::rayleigh_time_step(0.0015, m));
  world.add_body(0, 0, Vec3(-0.006, 0.0005, 0.0003), Vec3(0.8, 0.05, 0), Quat::Identity(), Vec3(10, -20, 5), 0);
  world.add_body(0, 0, Vec3(0.006, -0.0004, 0.0), Vec3(-0.7, 0, 0.1), Quat(Eigen::AngleAxisd(1.0, Vec3(1, 2, 3).normalized())),
                 Vec3(-5, 8, 30), 1);
  world.initialize();
  auto totals = [&](Vec3& p, Vec3& l, double& energy) {
    const auto& b = world.bodies();
    p.setZero(), l.setZero(), energy = 0;
    for (std::size_t i = 0; i < b.size(); ++i) {
      p += b.mass[i] * b.velocity[i];
      l += b.position[i].cross(b.mass[i] * b.velocity[i]) + b.angular_momentum(i);
      energy += b.translational_energy(i) + b.rotational_energy(i);
    }
  };
  ClumpCollision c;
  totals(c.p0, c.l0, c.e0);
  const auto rec = testing::run_impact(world, 2'000'000);
  EXPECT_GT(rec.contact_steps, 10);
  totals(c.p1, c.l1, c.e1);
  return c;
}

TEST(ClumpCollision, ConservesLinearMomentumAlways) {
  const auto c = collide_clumps(0.4, 0.5, 0.1);
  EXPECT_LT((c.p1 - c.p0).norm(), 1e-12 * c.p0.norm() + 1e-18);
  EXPECT_LT(c.e1, c.e0);
}

TEST(ClumpCollision, ConservesAngularMomentumWithoutRollingFriction) {
  const auto c = collide_clumps(0.4, 0.5, 0.0);
  EXPECT_LT((c.l1 - c.l0).norm(), 1e-10 * c.l0.norm());
}

TEST(ClumpCollision, ConservesEnergyWhenElasticAndFrictionless) {
  const auto c = collide_clumps(1.0, 0.0, 0.0);
  EXPECT_NEAR(c.e1, c.e0, 1e-6 * c.e0);
}

// ---- Inclines ------------------------------------------------------------------------------------------------------
// The incline is the plane z = 0 with gravity tilted by beta: the same physics, simpler geometry.
double speed_after(const body::Shape& shape, double mu, double beta_deg, double distance, double& x_travelled) {
  const double g = 9.81, beta = beta_deg * kPi / 180;
  const auto m = make_material(1e8, 0.3, 1200);
  auto world = testing::make_world({m, testing::rigid_material(0.3)}, {0.5, mu, 0.0}, {shape},
                                   0.05 * body::rayleigh_time_step(shape.min_radius(), m),
                                   Vec3(g * std::sin(beta), 0, -g * std::cos(beta)));
  testing::add_ground(world, 1);
  double lowest = 1e9;
  for (std::size_t k = 0; k < shape.radius.size(); ++k) lowest = std::min(lowest, shape.local_center[k].z() - shape.radius[k]);
  world.add_body(0, 0, Vec3(0, 0, -lowest), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), 0);
  world.initialize();
  while (world.bodies().position[0].x() < distance && world.time() < 5.0) world.step();
  x_travelled = world.bodies().position[0].x();
  return world.bodies().velocity[0].x();
}

TEST(Incline, SphereRollsAtTheAnalyticSpeed) {
  const double beta = 20, s = 0.05;
  double x = 0;
  const double v = speed_after(testing::sphere_shape(0.002), 0.5, beta, s, x);
  EXPECT_NEAR(v, std::sqrt(10.0 / 7.0 * 9.81 * x * std::sin(beta * kPi / 180)), 0.01 * v);
}

TEST(Incline, FlatClumpSlidesAtTheAnalyticSpeed) {
  const double beta = 30, mu = 0.3, s = 0.05, r = 0.002;
  auto shape = testing::clump_shape({Vec3(0, 0, 0), Vec3(0.003, 0, 0), Vec3(0.0015, 0.0026, 0)}, {r, r, r});
  double x = 0;
  const double v = speed_after(shape, mu, beta, s, x);
  const double b = beta * kPi / 180;
  EXPECT_NEAR(v, std::sqrt(2 * 9.81 * x * (std::sin(b) - mu * std::cos(b))), 0.01 * v);
}

// A single sphere's orientation step is Eigen's angle-axis rotation; the step skips the sine and cosine where their
// correctly rounded values are x and 1. Both the premise (this libm's values) and the step's bits are checked.
TEST(SphereRotation, TinyHalfAnglesHaveSineXAndCosineOne) {
  for (double x = 0x1p-27; x > 1e-300; x *= 0.73) {
    const double below = std::nextafter(x, 0.0);
    EXPECT_EQ(std::sin(below), below) << below;
    EXPECT_EQ(std::cos(below), 1.0) << below;
    EXPECT_EQ(std::sin(-below), -below) << below;
    EXPECT_EQ(1.0 - (below * below) * 0.5, 1.0) << below;  // the form half_angle_sin_cos uses below 2^-26
    double s = 0, c = 0;
    integrate::half_angle_sin_cos(below, s, c);
    EXPECT_EQ(s, below) << below;
    EXPECT_EQ(c, 1.0) << below;
  }
}

TEST(SphereRotation, SmallHalfAnglesHaveSineXAndCosineOneLessHalfTheSquare) {
  // [2^-27, 2^-26): sin x = x and cos x = 1 - fl(x^2)/2 (integrate::half_angle_sin_cos), this libm's bits.
  const auto check = [](double x) {
    for (const double v : {x, -x}) {
      ASSERT_EQ(std::sin(v), v) << v;
      ASSERT_EQ(std::cos(v), 1.0 - (v * v) * 0.5) << v;
      double s = 0, c = 0;
      integrate::half_angle_sin_cos(v, s, c);
      ASSERT_EQ(s, std::sin(v)) << v;
      ASSERT_EQ(c, std::cos(v)) << v;
    }
  };
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  for (int i = 0; i < 1000000; ++i) check(0x1p-27 * mantissa(rng));
  // Every double within 2^18 ulps of the point (x^2 = 2^-53) where the cosine's rounding changes, and the ends.
  int ones = 0, below_one = 0;
  double x = std::sqrt(0x1p-53);
  for (int k = 0; k < (1 << 18); ++k) x = std::nextafter(x, 0.0);
  for (int k = 0; k < (1 << 19); ++k, x = std::nextafter(x, 1.0)) {
    check(x);
    (std::cos(x) == 1.0 ? ones : below_one) += 1;
  }
  EXPECT_GT(ones, 1000);  // both roundings met
  EXPECT_GT(below_one, 1000);
  check(0x1p-27);
  check(std::nextafter(0x1p-26, 0.0));
}

TEST(SphereRotation, IsEigensAngleAxisRotationBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-20.0, 3.0);
  int slow = 0, small = 0;
  for (int i = 0; i < 200000; ++i) {
    const Vec3 omega = Vec3(unit(rng), unit(rng), unit(rng)) * std::pow(10.0, exponent(rng));
    const Quat q = Quat(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    const double dt = 1e-6 * (1.5 + unit(rng));
    const double angle = omega.norm() * dt;
    slow += 0.5 * angle >= 0x1p-27;
    small += 0.5 * angle >= 0x1p-27 && 0.5 * angle < 0x1p-26;
    const Quat expected = (Quat(Eigen::AngleAxisd(angle, omega.normalized())) * q).normalized();
    const Quat got = integrate::rotate_by(q, omega, dt);
    ASSERT_EQ(got.coeffs(), expected.coeffs()) << "omega " << omega.transpose() << " dt " << dt;
  }
  EXPECT_GT(slow, 10000);  // every branch taken
  EXPECT_LT(slow, 190000);
  EXPECT_GT(small, 500);
}

TEST(SphereRotation, ManySpheresAtOnceGiveTheBitsOfOneAtATime) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-20.0, 4.0);
  const std::size_t n = 3001;  // not a multiple of the lane block
  std::vector<Quat> q(n), expected(n);
  std::vector<Vec3> omega(n);
  std::vector<std::uint32_t> listed;
  const double dt = 9.7e-7;
  for (std::size_t b = 0; b < n; ++b) {
    q[b] = Quat(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    omega[b] = Vec3(unit(rng), unit(rng), unit(rng)) * std::pow(10.0, exponent(rng));
    if (b % 17 == 0) omega[b].setZero();
    if (b % 5 == 3) omega[b].y() = 0.0;
    expected[b] = q[b];
    if (b % 7 != 0) {  // every seventh body is not listed and must stay as it is
      listed.push_back(static_cast<std::uint32_t>(b));
      expected[b] = integrate::rotate_by(q[b], omega[b], dt);
    }
  }
  integrate::rotate_spheres(q.data(), omega.data(), listed.data(), listed.size(), dt);
  for (std::size_t b = 0; b < n; ++b)
    ASSERT_EQ(q[b].coeffs(), expected[b].coeffs()) << "body " << b << " omega " << omega[b].transpose();
}

TEST(SphereSteps, LanesGiveTheBitsOfTheStepsOnVec3) {
  // World::first_half and second_half for a single sphere, written on Vec3 as there.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-6.0, 2.0);
  const std::size_t n = 77;
  const double dt = 9.7e-7;
  std::vector<Vec3> x(n), v(n), w(n), f(n), t(n), inertia(n);
  std::vector<Quat> q(n);
  std::vector<double> m(n);
  std::vector<std::uint32_t> all(n);
  for (std::size_t b = 0; b < n; ++b) {
    x[b] = Vec3(unit(rng), unit(rng), unit(rng)), v[b] = Vec3(unit(rng), unit(rng), unit(rng));
    w[b] = Vec3(unit(rng), unit(rng), unit(rng)) * std::pow(10.0, exponent(rng));
    f[b] = Vec3(unit(rng), unit(rng), unit(rng)) * 1e-3, t[b] = Vec3(unit(rng), unit(rng), unit(rng)) * 1e-9;
    m[b] = 1e-4 * (1.5 + unit(rng)), inertia[b] = Vec3::Constant(1e-11 * (1.5 + unit(rng)));
    q[b] = Quat(unit(rng), unit(rng), unit(rng), unit(rng)).normalized();
    all[b] = static_cast<std::uint32_t>(b);
  }
  auto xe = x, ve = v, we = w;
  auto qe = q;
  for (std::size_t b = 0; b < n; ++b) {
    const double inv_m = 1.0 / m[b];
    ve[b] += (0.5 * dt * inv_m) * f[b];
    xe[b] += dt * ve[b];
    we[b] += (0.5 * dt / inertia[b].x()) * t[b];
    qe[b] = integrate::rotate_by(qe[b], we[b], dt);
    ve[b] += (0.5 * dt / m[b]) * f[b];
    we[b] += (0.5 * dt / inertia[b].x()) * t[b];
  }
  const integrate::SphereColumns columns{x.data(), v.data(), w.data(), q.data(),
                                         f.data(), t.data(), m.data(), inertia.data()};
  integrate::sphere_first_half(columns, all.data(), n, dt);
  integrate::sphere_second_half(columns, all.data(), n, dt);
  for (std::size_t b = 0; b < n; ++b) {
    ASSERT_EQ(x[b], xe[b]) << b;
    ASSERT_EQ(v[b], ve[b]) << b;
    ASSERT_EQ(w[b], we[b]) << b;
    ASSERT_EQ(q[b].coeffs(), qe[b].coeffs()) << b;
  }
}

}  // namespace
}  // namespace cordem
