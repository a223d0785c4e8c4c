// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Union-of-spheres mass properties by the divergence theorem over the exposed sphere surfaces.
//
// Method. For a solid D with outward normal n on its boundary,
//   V = 1/3 ∮ x·n dA,   ∫ x_k dV = 1/4 ∮ x_k (x·n) dA,   ∫ x_j x_k dV = 1/5 ∮ x_j x_k (x·n) dA
// (div(x) = 3, div(x_k x) = 4 x_k, div(x_j x_k x) = 5 x_j x_k). The boundary of a union of spheres is
// the part of each sphere surface not inside any other sphere. On sphere i, another sphere j covers a
// spherical cap; on each latitude circle (polar angle θ) the covered part of every cap is one arc whose
// end points are known in closed form, so the exposed arcs are exact and the φ-integral of every
// monomial cos^a φ sin^b φ (a + b ≤ 3) over them is evaluated analytically. Only θ is integrated
// numerically: the θ range is split wherever the arc structure changes (a cap's first/last latitude,
// and the latitudes of the points where two cap boundaries cross), and each piece is integrated by
// Gauss-Legendre after the substitution θ = (a+b)/2 - (b-a)/2 cos t, which turns the square-root
// behaviour of arc lengths at a cap's tangent latitude into a smooth function of t. The result is
// exact up to rounding (a Monte Carlo or voxel estimate would need ~1e12 samples for 1e-6).
#include "geometry/mass_properties.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

namespace cordem::geometry {

namespace {

// Points per θ sub-interval. Each piece's integrand is analytic after the cosine substitution; with
// the adaptive bisection below, results are invariant under rotation of the input to ~1e-14.
constexpr int kGaussPoints = 16;
// Bisection stops when two halves agree with the whole piece to this (absolute, on the unit sphere).
constexpr double kPieceTolerance = 1e-14;
constexpr int kMaxBisections = 12;

struct GaussRule {
  std::array<double, kGaussPoints> node{};    // on [-1, 1]
  std::array<double, kGaussPoints> weight{};
};

// Gauss-Legendre nodes by Newton iteration on P_n (Eigen and our other dependencies have no
// quadrature rules, and the recurrence is ten lines).
GaussRule make_gauss_rule() {
  constexpr int n = kGaussPoints;
  // P_n(x) and P_n'(x) by the three-term recurrence.
  auto legendre = [](double x) {
    double p0 = 1.0;
    double p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    return std::array<double, 2>{p1, n * (x * p1 - p0) / (x * x - 1.0)};
  };
  GaussRule rule;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int iter = 0; iter < 100; ++iter) {
      const auto [p, dp] = legendre(x);
      const double dx = p / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    const double dp = legendre(x)[1];
    rule.node[static_cast<std::size_t>(i)] = x;
    rule.weight[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
  return rule;
}

const GaussRule& gauss_rule() {
  static const GaussRule rule = make_gauss_rule();
  return rule;
}

// The part of sphere i's surface inside sphere j: unit directions n with n·axis > cos_half_angle.
struct Cap {
  Vec3 axis;              // unit vector from centre i towards centre j
  double cos_half_angle;  // h / r_i with h = (d² + r_i² - r_j²) / (2 d)
  double rho;             // |axis| projected on the xy-plane
  double phi0;            // azimuth of axis
  double theta;           // polar angle of axis
};

// Sum over arcs of ∫ cos^a φ sin^b φ dφ, indexed [a][b], a + b ≤ 3.
using ArcMoments = std::array<std::array<double, 4>, 4>;

// Antiderivatives F_ab(φ) of cos^a φ sin^b φ.
ArcMoments antiderivatives(double phi) {
  const double c = std::cos(phi);
  const double s = std::sin(phi);
  ArcMoments f{};
  f[0][0] = phi;
  f[1][0] = s;
  f[0][1] = -c;
  f[2][0] = 0.5 * phi + 0.5 * s * c;
  f[0][2] = 0.5 * phi - 0.5 * s * c;
  f[1][1] = 0.5 * s * s;
  f[3][0] = s - s * s * s / 3.0;
  f[0][3] = -c + c * c * c / 3.0;
  f[2][1] = -c * c * c / 3.0;
  f[1][2] = s * s * s / 3.0;
  return f;
}

void add_arc(ArcMoments& m, double lo, double hi) {
  const ArcMoments a = antiderivatives(lo);
  const ArcMoments b = antiderivatives(hi);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; i + j < 4; ++j) m[i][j] += b[i][j] - a[i][j];
}

// Exposed-arc moments of the latitude circle at polar angle θ (sin_t, cos_t) of a sphere with the given caps.
// Returns false when the whole circle is covered.
bool exposed_arc_moments(const std::vector<Cap>& caps, double sin_t, double cos_t,
                         std::vector<std::array<double, 2>>& covered, ArcMoments& m) {
  constexpr double two_pi = 2.0 * kPi;
  covered.clear();
  for (const Cap& cap : caps) {
    // n·axis = sinθ ρ cos(φ - φ0) + cosθ axis_z > cos α  <=>  cos(φ - φ0) > s.
    const double num = cap.cos_half_angle - cap.axis.z() * cos_t;
    const double den = cap.rho * sin_t;
    if (num >= den) continue;       // s ≥ 1: this latitude misses the cap
    if (num <= -den) return false;  // s ≤ -1: the whole latitude lies in the cap
    const double half = std::acos(num / den);
    double lo = std::fmod(cap.phi0 - half, two_pi);
    if (lo < 0) lo += two_pi;
    const double hi = lo + 2.0 * half;
    if (hi > two_pi) {
      covered.push_back({lo, two_pi});
      covered.push_back({0.0, hi - two_pi});
    } else {
      covered.push_back({lo, hi});
    }
  }
  m = ArcMoments{};
  std::sort(covered.begin(), covered.end());
  double cursor = 0.0;
  for (const auto& iv : covered) {
    if (iv[0] > cursor) add_arc(m, cursor, iv[0]);
    cursor = std::max(cursor, iv[1]);
  }
  if (cursor < two_pi) add_arc(m, cursor, two_pi);
  return true;
}

// Removes caps lying inside another cap (of identical caps the first stays): they change neither the
// covered set nor, once gone, the breakpoints. Overlapping grain layouts have many of them.
void drop_nested_caps(std::vector<Cap>& caps) {
  std::vector<bool> keep(caps.size(), true);
  for (std::size_t j = 0; j < caps.size(); ++j) {
    const double alpha_j = std::acos(std::clamp(caps[j].cos_half_angle, -1.0, 1.0));
    for (std::size_t k = 0; k < caps.size() && keep[j]; ++k) {
      if (k == j || !keep[k]) continue;
      const double alpha_k = std::acos(std::clamp(caps[k].cos_half_angle, -1.0, 1.0));
      const double between = std::acos(std::clamp(caps[j].axis.dot(caps[k].axis), -1.0, 1.0));
      const bool inside = between + alpha_j <= alpha_k;
      const bool identical = between + alpha_j == alpha_k && alpha_j == alpha_k;
      if (inside && (!identical || k < j)) keep[j] = false;
    }
  }
  std::size_t out = 0;
  for (std::size_t j = 0; j < caps.size(); ++j)
    if (keep[j]) caps[out++] = caps[j];
  caps.resize(out);
}

// Polar angle of a unit vector, accurate near the poles (acos loses digits there).
double polar_angle(const Vec3& u) { return std::atan2(std::hypot(u.x(), u.y()), u.z()); }

// θ values where the exposed-arc structure of a sphere with these caps can change.
std::vector<double> breakpoints(const std::vector<Cap>& caps) {
  std::vector<double> b{0.0, kPi};
  auto push = [&b](double t) {
    if (t > 0.0 && t < kPi) b.push_back(t);
  };
  for (const Cap& cap : caps) {
    // A latitude θ meets the cap boundary iff |θ - θ_u| ≤ α ≤ min(θ + θ_u, 2π - θ - θ_u).
    const double alpha = std::acos(std::clamp(cap.cos_half_angle, -1.0, 1.0));
    push(cap.theta - alpha);
    push(cap.theta + alpha);
    push(alpha - cap.theta);
    push(2.0 * kPi - alpha - cap.theta);
  }
  // Crossing points of two cap boundaries: there one arc end overtakes another.
  for (std::size_t a = 0; a < caps.size(); ++a) {
    for (std::size_t c = a + 1; c < caps.size(); ++c) {
      const Vec3& ua = caps[a].axis;
      const Vec3& ub = caps[c].axis;
      const double g = ua.dot(ub);
      const double one_minus_g2 = 1.0 - g * g;
      if (one_minus_g2 < 1e-14) continue;  // concentric boundaries: no isolated crossing
      const double ca = caps[a].cos_half_angle;
      const double cb = caps[c].cos_half_angle;
      const double x = (ca - g * cb) / one_minus_g2;
      const double y = (cb - g * ca) / one_minus_g2;
      const double in_plane = x * x + y * y + 2.0 * x * y * g;
      const double z2 = (1.0 - in_plane) / one_minus_g2;
      if (z2 < 0.0) continue;
      const Vec3 w = ua.cross(ub);
      const Vec3 base = x * ua + y * ub;
      const double z = std::sqrt(z2);
      for (const Vec3& point : {Vec3(base + z * w), Vec3(base - z * w)}) {
        const Vec3 n = point.normalized();
        // A crossing strictly inside a third cap is hidden: the covered set does not change there.
        bool hidden = false;
        for (std::size_t m = 0; m < caps.size() && !hidden; ++m)
          hidden = m != a && m != c && n.dot(caps[m].axis) > caps[m].cos_half_angle + 1e-12;
        if (!hidden) push(polar_angle(n));
      }
    }
  }
  std::sort(b.begin(), b.end());
  return b;
}

// Integrals over the exposed part of the unit sphere of the monomials n^α, |α| ≤ 3 (dA = sinθ dθ dφ).
// They do not depend on where the sphere is, so the quadrature's stopping rule does not either: a
// sphere far from the reference origin would otherwise drown its own increments in the rounding of
// ctr·n terms and bisect to full depth without ever converging.
struct SurfaceMoments {
  double n0 = 0;
  Vec3 n1 = Vec3::Zero();
  Mat3 n2 = Mat3::Zero();
  std::array<Mat3, 3> n3{Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};  // n3[a](j, k) = ∫ n_a n_j n_k
};

SurfaceMoments sum(const SurfaceMoments& a, const SurfaceMoments& b) {
  SurfaceMoments s;
  s.n0 = a.n0 + b.n0;
  s.n1 = a.n1 + b.n1;
  s.n2 = a.n2 + b.n2;
  for (std::size_t i = 0; i < 3; ++i) s.n3[i] = a.n3[i] + b.n3[i];
  return s;
}

// Largest difference of two estimates; every monomial integral is at most 4π.
double difference(const SurfaceMoments& a, const SurfaceMoments& b) {
  double d = std::abs(a.n0 - b.n0);
  d = std::max(d, (a.n1 - b.n1).cwiseAbs().maxCoeff());
  d = std::max(d, (a.n2 - b.n2).cwiseAbs().maxCoeff());
  for (std::size_t i = 0; i < 3; ++i) d = std::max(d, (a.n3[i] - b.n3[i]).cwiseAbs().maxCoeff());
  return d;
}

// The monomial integrals of one latitude θ over its exposed arcs, times the quadrature weight.
void add_latitude(const std::vector<Cap>& caps, double theta, double weight,
                  std::vector<std::array<double, 2>>& covered, SurfaceMoments& out) {
  const double st = std::sin(theta);
  const double ct = std::cos(theta);
  ArcMoments m{};
  if (!exposed_arc_moments(caps, st, ct, covered, m)) return;

  // n = (sθ cφ, sθ sφ, cθ): a monomial with e_x, e_y, e_z factors is sθ^(e_x+e_y) cθ^e_z m[e_x][e_y].
  const std::array<double, 4> sp{1.0, st, st * st, st * st * st};
  const std::array<double, 4> cp{1.0, ct, ct * ct, ct * ct * ct};
  auto mono_of = [&](std::initializer_list<int> axes) {
    std::array<std::size_t, 3> e{0, 0, 0};
    for (int a : axes) ++e[static_cast<std::size_t>(a)];
    return sp[e[0] + e[1]] * cp[e[2]] * m[e[0]][e[1]];
  };
  const double w = weight * st;
  out.n0 += w * m[0][0];
  for (int a = 0; a < 3; ++a) {
    out.n1[a] += w * mono_of({a});
    for (int j = 0; j < 3; ++j) {
      out.n2(a, j) += w * mono_of({a, j});
      for (int k = 0; k < 3; ++k) out.n3[static_cast<std::size_t>(a)](j, k) += w * mono_of({a, j, k});
    }
  }
}

// Gauss-Legendre over θ ∈ [lo, hi] after θ = mid - half cos t, t ∈ [0, π] (dθ = half sin t dt).
SurfaceMoments integrate_piece(const std::vector<Cap>& caps, double lo, double hi,
                               std::vector<std::array<double, 2>>& covered) {
  const GaussRule& rule = gauss_rule();
  const double mid = 0.5 * (lo + hi);
  const double half = 0.5 * (hi - lo);
  SurfaceMoments out;
  for (std::size_t q = 0; q < rule.node.size(); ++q) {
    const double t = 0.5 * kPi * (rule.node[q] + 1.0);
    const double weight = 0.5 * kPi * rule.weight[q] * half * std::sin(t);
    add_latitude(caps, mid - half * std::cos(t), weight, covered, out);
  }
  return out;
}

// Each piece is analytic inside, but a breakpoint just outside it (two crossings a hair apart) leaves
// a near-singularity that slows a fixed rule; bisect until the halves agree with the whole.
SurfaceMoments integrate_adaptive(const std::vector<Cap>& caps, double lo, double hi, const SurfaceMoments& whole,
                                  int depth, std::vector<std::array<double, 2>>& covered) {
  const double mid = 0.5 * (lo + hi);
  const SurfaceMoments left = integrate_piece(caps, lo, mid, covered);
  const SurfaceMoments right = integrate_piece(caps, mid, hi, covered);
  const SurfaceMoments both = sum(left, right);
  if (depth >= kMaxBisections || difference(both, whole) < kPieceTolerance) return both;
  return sum(integrate_adaptive(caps, lo, mid, left, depth + 1, covered),
             integrate_adaptive(caps, mid, hi, right, depth + 1, covered));
}

SurfaceMoments exposed_surface_moments(const std::vector<Cap>& caps) {
  const std::vector<double> b = breakpoints(caps);
  std::vector<std::array<double, 2>> covered;
  covered.reserve(2 * caps.size());
  SurfaceMoments out;
  for (std::size_t piece = 0; piece + 1 < b.size(); ++piece) {
    const double lo = b[piece];
    const double hi = b[piece + 1];
    if (!(hi > lo)) continue;
    const SurfaceMoments whole = integrate_piece(caps, lo, hi, covered);
    out = sum(out, integrate_adaptive(caps, lo, hi, whole, 0, covered));
  }
  return out;
}

// Volume integrals of the union, as surface integrals about the reference origin.
struct Moments {
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

// Adds one sphere's share of the divergence-theorem integrals: on its surface x = ctr + r n,
// x·n = r + ctr·n and dA = r² dΩ, which makes every integrand a polynomial in n of degree ≤ 3.
void add_sphere(const Vec3& ctr, double r, const SurfaceMoments& s, Moments& out) {
  Mat3 n3c = Mat3::Zero();  // n3c(j, k) = Σ_a ctr_a ∫ n_a n_j n_k
  for (std::size_t a = 0; a < 3; ++a) n3c += ctr[static_cast<Eigen::Index>(a)] * s.n3[a];
  const double area = r * r;
  const double xn = r * s.n0 + ctr.dot(s.n1);  // ∫ x·n
  const Vec3 v = r * s.n1 + s.n2 * ctr;         // ∫ n (x·n)
  const Vec3 x_xn = ctr * xn + r * v;           // ∫ x (x·n)
  // ∫ x xᵀ (x·n) = ctr ctrᵀ xn + r (ctr vᵀ + v ctrᵀ) + r² ∫ n nᵀ (x·n), the last being r n2 + n3c.
  const Mat3 xx_xn =
      ctr * ctr.transpose() * xn + r * (ctr * v.transpose() + v * ctr.transpose()) + r * r * (r * s.n2 + n3c);
  out.volume += area * xn / 3.0;
  out.first += area * x_xn / 4.0;
  out.second += area * xx_xn / 5.0;
}

void validate(std::span<const Vec3> centers, std::span<const double> radii) {
  if (centers.empty()) throw std::invalid_argument("a union of spheres needs at least one sphere");
  if (centers.size() > kMaxUnionSpheres)
    throw std::invalid_argument(fmt::format("{} spheres: at most {} are taken (the exact mass properties cost ~n²)",
                                            centers.size(), kMaxUnionSpheres));
  if (centers.size() != radii.size())
    throw std::invalid_argument(
        fmt::format("{} sphere centres but {} radii", centers.size(), radii.size()));
  for (std::size_t i = 0; i < centers.size(); ++i) {
    if (!centers[i].allFinite()) throw std::invalid_argument(fmt::format("sphere {}: centre is not finite", i));
    if (!std::isfinite(radii[i]) || !(radii[i] > 0.0))
      throw std::invalid_argument(fmt::format("sphere {}: radius {} is not positive and finite", i, radii[i]));
  }
  // The surface integrals carry terms of size r² |x| that cancel in the sum, so the relative error
  // grows like ε · span / r: at a million radii it is ~1e-10, beyond that the result means little
  // (and such a layout is a unit mix-up far more often than a grain).
  constexpr double kMaxSpanInRadii = 1e6;
  Vec3 lo = centers[0];
  Vec3 hi = centers[0];
  for (const Vec3& c : centers) {
    lo = lo.cwiseMin(c);
    hi = hi.cwiseMax(c);
  }
  const double span = (hi - lo).norm();
  const double smallest = *std::min_element(radii.begin(), radii.end());
  if (span > kMaxSpanInRadii * smallest)
    throw std::invalid_argument(fmt::format(
        "sphere centres span {:g} but the smallest radius is {:g}: more than {:g} radii apart, the mass "
        "properties would lose their precision (mixed length units?)",
        span, smallest, kMaxSpanInRadii));
}

}  // namespace

MassProperties union_of_spheres(std::span<const Vec3> centers, std::span<const double> radii) {
  validate(centers, radii);
  const std::size_t n = centers.size();

  // A sphere inside another adds nothing; of identical duplicates the first is kept.
  std::vector<bool> active(n, true);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n && active[i]; ++j) {
      if (i == j) continue;
      const double d = (centers[i] - centers[j]).norm();
      if (d + radii[i] <= radii[j] && (radii[i] < radii[j] || d > 0.0 || j < i)) active[i] = false;
    }
  }

  // Work in a fixed, generically tilted frame about the mean centre: grain layouts often put centres
  // on coordinate axes, which would put cap boundaries through the poles of the θ parametrisation
  // (harmless in exact arithmetic, but it stacks breakpoints). The tilt is arbitrary.
  Vec3 origin = Vec3::Zero();
  std::size_t n_active = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (active[i]) {
      origin += centers[i];
      ++n_active;
    }
  origin /= static_cast<double>(n_active);
  const Mat3 tilt = Eigen::AngleAxisd(0.9162, Vec3(0.3187, 0.8411, 0.4369).normalized()).toRotationMatrix();
  std::vector<Vec3> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = tilt.transpose() * (centers[i] - origin);

  Moments total;
  std::vector<Cap> caps;
  for (std::size_t i = 0; i < n; ++i) {
    if (!active[i]) continue;
    caps.clear();
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !active[j]) continue;
      const Vec3 delta = c[j] - c[i];
      const double d = delta.norm();
      if (d >= radii[i] + radii[j]) continue;  // apart or touching: a zero-area contact
      Cap cap;
      cap.axis = delta / d;
      cap.cos_half_angle = (d * d + radii[i] * radii[i] - radii[j] * radii[j]) / (2.0 * d * radii[i]);
      cap.rho = std::hypot(cap.axis.x(), cap.axis.y());
      cap.phi0 = std::atan2(cap.axis.y(), cap.axis.x());
      cap.theta = polar_angle(cap.axis);
      caps.push_back(cap);
    }
    drop_nested_caps(caps);
    add_sphere(c[i], radii[i], exposed_surface_moments(caps), total);
  }

  MassProperties out;
  out.volume = total.volume;
  const Vec3 centroid_tilted = total.first / total.volume;
  const Mat3 s = total.second - total.volume * centroid_tilted * centroid_tilted.transpose();
  const Mat3 s_sym = 0.5 * (s + s.transpose());
  const Mat3 inertia_tilted = s_sym.trace() * Mat3::Identity() - s_sym;
  out.centroid = origin + tilt * centroid_tilted;
  out.inertia_per_density = tilt * inertia_tilted * tilt.transpose();
  return out;
}

}  // namespace cordem::geometry
