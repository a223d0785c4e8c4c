// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Kernel benchmarks: one Hertz-Mindlin evaluation, one World step of N spheres settling in a box, and the steps of
// the collision test: a 42-sphere grain sliding down a plate, and two grains in flight.
#include "contact/hertz_mindlin.hpp"
#include "scene/collision_config.hpp"
#include "support/world_builder.hpp"

#include <benchmark/benchmark.h>

#include <random>

namespace cordem {
namespace {

void BM_HertzMindlinContact(benchmark::State& state) {
  body::Material m{"maize", 1164, 0.4, 1.37e8};
  const auto pair = body::make_pair_params(m, m, {0.45, 0.372, 0.0607});
  Vec3 history(1e-7, -2e-7, 0);
  contact::HertzMindlinInput in{Vec3(0.6, 0.0, 0.8), 2e-5, Vec3(0.01, 0.02, -0.3), 1e-3, 1.5e-4};
  const contact::ContactOptions opt;
  for (auto _ : state) {
    auto r = contact::hertz_mindlin(pair, in, history, 1e-7, opt);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(history);
  }
}
BENCHMARK(BM_HertzMindlinContact);

// N spheres (R = 2 mm) on a jittered lattice above the floor of a box, stepped until they pack, then timed.
void BM_WorldStepSpheres(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const double r = 0.002;
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  auto world = testing::make_world({maize, testing::rigid_material(0.3)}, {0.5, 0.372, 0.0607},
                                   {testing::sphere_shape(r)}, 0.05 * body::rayleigh_time_step(r, maize),
                                   Vec3(0, 0, -9.81));
  const int side = static_cast<int>(std::ceil(std::cbrt(n)));
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-0.1 * r, 0.1 * r);
  int placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int j = 0; j < side && placed < n; ++j)
      for (int i = 0; i < side && placed < n; ++i, ++placed)
        world.add_body(0, 0, Vec3(2.2 * r * i + jitter(rng), 2.2 * r * j + jitter(rng), r + 2.2 * r * k + jitter(rng)),
                       Vec3::Zero(), Quat::Identity(), Vec3::Zero(), placed);
  testing::add_ground(world, 1);
  world.initialize();
  for (int s = 0; s < 200; ++s) world.step();
  for (auto _ : state) world.step();
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["contacts"] = static_cast<double>(world.contacts().size());
}
BENCHMARK(BM_WorldStepSpheres)->Arg(10000)->Arg(50000)->Unit(benchmark::kMillisecond);

// The rig's slide: one maize grain (42 spheres) lying on a 50 deg steel plate, stepped as it slides; the argument
// switches the energy account (WorldConfig::track_energy) on. The plate is 2 km long: at about 5 m/s^2 the grain
// stays on it for the 10^7 steps (9 s) of a long benchmark run (a 2 m plate lost it after 0.9 s, and the benchmark
// then timed a free flight).
void BM_GrainSlideStep(benchmark::State& state) {
  const auto grain = scene::default_grain();
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  const auto steel = testing::make_material(2 * 7e10 * 1.3, 0.3, 7850, "steel");
  auto world = testing::make_world({maize, steel}, {0.5, 0.372, 0.0607}, {*grain}, 9.19e-7, Vec3(0, 0, -9.81), {}, 1,
                                   {.track_energy = state.range(0) != 0});
  const double beta = 50 * kPi / 180;
  const Vec3 down(std::cos(beta), 0, -std::sin(beta)), n(std::sin(beta), 0, std::cos(beta));
  Mat3 axes;
  axes.col(0) = down, axes.col(1) = n.cross(down), axes.col(2) = n;
  body::Wall plate;
  plate.material = 1;
  plate.geometry = body::SolidBoxWall{-0.006 * n, Quat(axes), Vec3(1000.0, 0.03, 0.006)};
  world.add_wall(plate);
  // Principal axis 3 (the thinnest) along the plate normal: the grain lies flat, just touching.
  world.add_body(0, 0, grain->max_radius() * n, Vec3::Zero(), Quat(axes), Vec3::Zero(), 0);
  world.initialize();
  for (int s = 0; s < 20000; ++s) world.step();  // settle onto the plate and start sliding
  for (auto _ : state) world.step();
  state.counters["contacts"] = static_cast<double>(world.contacts().size());
}
BENCHMARK(BM_GrainSlideStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Two grains approaching in free flight, contact detection every step (fast-forward off) or not (on).
void BM_TwoGrainsFlightStep(benchmark::State& state) {
  const bool fast_forward = state.range(0) != 0;
  const auto grain = scene::default_grain();
  const auto maize = testing::make_material(2 * 1.37e8 * 1.4, 0.4, 1164);
  auto world = testing::make_world({maize}, {0.5, 0.372, 0.0607}, {*grain}, 9.19e-7, Vec3::Zero(), {}, 1,
                                   {.fast_forward = fast_forward});
  world.add_body(0, 0, Vec3(-1, 0, 0), Vec3(1e-3, 0, 0), Quat::Identity(), Vec3(3, -5, 8), 0);
  world.add_body(0, 0, Vec3(1, 0, 0), Vec3(-1e-3, 0, 0), Quat::Identity(), Vec3(-2, 7, 1), 1);
  world.initialize();
  std::uint64_t simulated = 0;
  for (auto _ : state) simulated += world.advance(1000);
  state.counters["ns_per_simulated_step"] = benchmark::Counter(
      static_cast<double>(simulated) / static_cast<double>(state.iterations()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TwoGrainsFlightStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace cordem
