// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/wall_contact.hpp"

#include "core/vector_clones.hpp"

#include <algorithm>
#include <cmath>

namespace cordem::contact {

namespace {

void push_closest_point_hit(const Vec3& center, double radius, const Vec3& closest, const Vec3& fallback_normal,
                            std::uint32_t element, std::vector<WallHit>& out) {
  const Vec3 d = center - closest;
  const double dist = d.norm();
  if (dist >= radius) return;
  WallHit h;
  h.element = element;
  // A centre exactly on the surface has no direction of its own: take the surface normal.
  h.normal = dist > 1e-12 * radius ? Vec3(d / dist) : fallback_normal;
  h.overlap = radius - dist;
  out.push_back(h);
}

void plane_contact(const Vec3& c, double r, const body::PlaneWall& p, std::vector<WallHit>& out) {
  const double dist = (c - p.point).dot(p.normal);
  if (dist >= r) return;
  out.push_back({0, p.normal, r - dist});
}

void rectangle_contact(const Vec3& c, double r, const body::RectangleWall& w, std::vector<WallHit>& out) {
  const Vec3 rel = c - w.center;
  const double h = rel.dot(w.normal);
  if (!w.two_sided && h < 0.0) return;
  const double u = std::clamp(rel.dot(w.axis_u), -w.half_u, w.half_u);
  const double v = std::clamp(rel.dot(w.axis_v), -w.half_v, w.half_v);
  const Vec3 closest = w.center + u * w.axis_u + v * w.axis_v;
  push_closest_point_hit(c, r, closest, h >= 0.0 ? w.normal : Vec3(-w.normal), 0, out);
}

// A box's rotation as a matrix, computed once for all the spheres of a body.
struct BoxFrame {
  Mat3 to_space;  // columns: the box axes in space
  Vec3 center;
  Vec3 half_size;
  explicit BoxFrame(const body::SolidBoxWall& b)
      : to_space(b.orientation.toRotationMatrix()), center(b.center), half_size(b.half_size) {}
};

void box_contact(const Vec3& c, double r, const BoxFrame& b, std::vector<WallHit>& out) {
  const Vec3 local = b.to_space.transpose() * (c - b.center);
  const Vec3 clamped = local.cwiseMax(-b.half_size).cwiseMin(b.half_size);
  if (clamped != local) {
    // Most spheres are far from most boxes: reject in the box frame before going back to space.
    if ((local - clamped).squaredNorm() >= r * r) return;
    push_closest_point_hit(c, r, b.center + b.to_space * clamped, Vec3::UnitZ(), 0, out);
    return;
  }
  // Centre inside the box: push out through the nearest face.
  int axis = 0;
  double best = b.half_size[0] - std::abs(local[0]);
  for (int k = 1; k < 3; ++k) {
    const double gap = b.half_size[k] - std::abs(local[k]);
    if (gap < best) best = gap, axis = k;
  }
  out.push_back({0, Vec3((local[axis] >= 0.0 ? 1.0 : -1.0) * b.to_space.col(axis)), r + best});
}

struct MeshCandidate {
  WallHit hit;
  geometry::TriangleFeature feature;
  std::array<std::uint32_t, 2> feature_vertices;  // edge: sorted pair; vertex: (v, v); face: unused
};

bool is_face(geometry::TriangleFeature f) { return f == geometry::TriangleFeature::face; }

std::array<std::uint32_t, 2> feature_vertices(const std::array<std::uint32_t, 3>& tri, geometry::TriangleFeature f) {
  using F = geometry::TriangleFeature;
  auto edge = [](std::uint32_t a, std::uint32_t b) { return std::array<std::uint32_t, 2>{std::min(a, b), std::max(a, b)}; };
  switch (f) {
    case F::edge01: return edge(tri[0], tri[1]);
    case F::edge12: return edge(tri[1], tri[2]);
    case F::edge20: return edge(tri[2], tri[0]);
    case F::vertex0: return {tri[0], tri[0]};
    case F::vertex1: return {tri[1], tri[1]};
    case F::vertex2: return {tri[2], tri[2]};
    case F::face: break;
  }
  return {0, 0};
}

bool triangle_has(const std::array<std::uint32_t, 3>& tri, std::uint32_t v) {
  return tri[0] == v || tri[1] == v || tri[2] == v;
}

void mesh_contact(const Vec3& c, double r, const body::MeshWall& w, const TriangleGrid* grid,
                  std::vector<WallHit>& out) {
  const geometry::TriangleMesh& mesh = *w.mesh;
  thread_local std::vector<std::uint32_t> tris;
  thread_local std::vector<MeshCandidate> cands;
  tris.clear();
  cands.clear();
  if (grid) {
    grid->query(c, r, tris);
  } else {
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) tris.push_back(t);
  }
  for (std::uint32_t t : tris) {
    const auto& tri = mesh.triangles[t];
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3& b = mesh.vertices[tri[1]];
    const Vec3& cc = mesh.vertices[tri[2]];
    const geometry::TrianglePoint cp = geometry::closest_point_on_triangle(c, a, b, cc);
    const Vec3 face_normal = (b - a).cross(cc - a).normalized();
    std::vector<WallHit> one;
    const Vec3 side_normal = (c - a).dot(face_normal) >= 0.0 ? face_normal : Vec3(-face_normal);
    push_closest_point_hit(c, r, cp.point, side_normal, t, one);
    if (one.empty()) continue;
    cands.push_back({one.front(), cp.feature, feature_vertices(tri, cp.feature)});
  }
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const MeshCandidate& ci = cands[i];
    bool keep = true;
    if (!is_face(ci.feature)) {
      for (std::size_t j = 0; j < cands.size() && keep; ++j) {
        if (j == i) continue;
        const MeshCandidate& cj = cands[j];
        const auto& tri_j = mesh.triangles[cj.hit.element];
        if (is_face(cj.feature)) {
          // The edge or vertex belongs to a triangle that already carries a face contact.
          if (triangle_has(tri_j, ci.feature_vertices[0]) && triangle_has(tri_j, ci.feature_vertices[1])) keep = false;
        } else if (cj.feature_vertices == ci.feature_vertices && j < i) {
          keep = false;  // same edge or vertex reached from another triangle: keep the first
        }
      }
    }
    if (keep) out.push_back(ci.hit);
  }
}

}  // namespace

TriangleGrid::TriangleGrid(const geometry::TriangleMesh& mesh, double cell_size) : cell_(cell_size) {
  if (mesh.triangles.empty()) return;
  Vec3 lo = mesh.vertices.front(), hi = lo;
  for (const Vec3& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  // Keep the grid at a sane size: at most 16 cells per triangle (a floor of two triangles under small spheres
  // needs a handful of cells, not the 4e6 a huge mesh may use), and 4e6 in all. A coarser grid only returns more
  // candidates to the exact narrow phase, never fewer, so the contacts found do not depend on the cap.
  const double max_cells = std::clamp(16.0 * static_cast<double>(mesh.triangles.size()), 64.0, 4e6);
  const Vec3 ext = hi - lo;
  // Counted as cells per axis (at least one each): a flat mesh has a zero extent, and a product of extents
  // would then never coarsen the others (a fuzzed floor 1e16 cells wide).
  const auto cells = [&] { return ((ext / cell_).array().floor() + 1.0).prod(); };
  while (cells() > max_cells) cell_ *= 2.0;
  origin_ = lo;
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::floor(ext[k] / cell_)) + 1);
  const std::size_t ncell = static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  std::vector<std::uint32_t> count(ncell + 1, 0);
  auto cell_range = [&](std::uint32_t t, Eigen::Vector3i& a, Eigen::Vector3i& b) {
    const auto& tri = mesh.triangles[t];
    Vec3 tlo = mesh.vertices[tri[0]], thi = tlo;
    for (int k = 1; k < 3; ++k) tlo = tlo.cwiseMin(mesh.vertices[tri[k]]), thi = thi.cwiseMax(mesh.vertices[tri[k]]);
    for (int k = 0; k < 3; ++k) {
      a[k] = std::clamp(static_cast<int>(std::floor((tlo[k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
      b[k] = std::clamp(static_cast<int>(std::floor((thi[k] - origin_[k]) / cell_)), 0, dims_[k] - 1);
    }
  };
  auto cell_index = [&](int x, int y, int z) {
    return (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x;
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t i = 0; i < ncell; ++i) count[i + 1] += count[i];
      cell_start_ = count;
      items_.resize(count[ncell]);
      fill.assign(count.begin(), count.end() - 1);
    }
    for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
      Eigen::Vector3i a, b;
      cell_range(t, a, b);
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y)
          for (int x = a.x(); x <= b.x(); ++x) {
            const std::size_t ci = cell_index(x, y, z);
            if (pass == 0) ++count[ci + 1];
            else items_[fill[ci]++] = t;
          }
    }
  }
}

void TriangleGrid::query(const Vec3& center, double radius, std::vector<std::uint32_t>& out) const {
  if (cell_start_.empty()) return;
  Eigen::Vector3i a, b;
  for (int k = 0; k < 3; ++k) {
    const double lo = (center[k] - radius - origin_[k]) / cell_;
    const double hi = (center[k] + radius - origin_[k]) / cell_;
    if (!(hi >= 0.0) || !(lo < dims_[k])) return;  // outside the grid, or NaN
    // Clamped as doubles: a sphere far outside would overflow int before an integer clamp.
    a[k] = static_cast<int>(std::clamp(std::floor(lo), 0.0, dims_[k] - 1.0));
    b[k] = static_cast<int>(std::clamp(std::floor(hi), 0.0, dims_[k] - 1.0));
  }
  const std::size_t first = out.size();
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int x = a.x(); x <= b.x(); ++x) {
        const std::size_t ci = (static_cast<std::size_t>(z) * dims_.y() + y) * dims_.x() + x;
        for (std::uint32_t k = cell_start_[ci]; k < cell_start_[ci + 1]; ++k) out.push_back(items_[k]);
      }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
  out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
}

void sphere_wall_contacts(const Vec3& center, double radius, const body::Wall& wall, const TriangleGrid* grid,
                          std::vector<WallHit>& out) {
  std::visit(
      [&](const auto& g) {
        using G = std::decay_t<decltype(g)>;
        if constexpr (std::is_same_v<G, body::PlaneWall>) plane_contact(center, radius, g, out);
        else if constexpr (std::is_same_v<G, body::RectangleWall>) rectangle_contact(center, radius, g, out);
        else if constexpr (std::is_same_v<G, body::SolidBoxWall>) box_contact(center, radius, BoxFrame(g), out);
        else mesh_contact(center, radius, g, grid, out);
      },
      wall.geometry);
}

namespace {

constexpr std::size_t kBoxLanes = 64;

// box_contact's arithmetic for spheres whose centres lie outside the box, in vector lanes, in the order Eigen's SSE2
// code evaluates it: the transposed rotation times a vector as (m0 v0 + m1 v1) + m2 v2 per coefficient; the rotation
// times a vector the same for the first two coefficients (one packet) and as m0 v0 + (m1 v1 + m2 v2) for the third;
// squared norms as (x^2 + y^2) + z^2. So each lane has the bits of one box_contact
// (BoxContact.ManySpheresAtOnceGiveTheBitsOfOneAtATime checks it, so another Eigen or other flags cannot change it
// unseen).
struct BoxLanes {
  alignas(64) double cx[kBoxLanes], cy[kBoxLanes], cz[kBoxLanes], r[kBoxLanes];
  alignas(64) double nx[kBoxLanes], ny[kBoxLanes], nz[kBoxLanes], overlap[kBoxLanes];
  alignas(64) char outside[kBoxLanes], hit[kBoxLanes];
};

CORDEM_VECTOR_CLONES
void box_lanes(BoxLanes& l, std::size_t n, const BoxFrame& b) {
  const Mat3& m = b.to_space;
  const double m00 = m(0, 0), m01 = m(0, 1), m02 = m(0, 2), m10 = m(1, 0), m11 = m(1, 1), m12 = m(1, 2), m20 = m(2, 0),
               m21 = m(2, 1), m22 = m(2, 2);
  const double ox = b.center.x(), oy = b.center.y(), oz = b.center.z();
  const double hx = b.half_size.x(), hy = b.half_size.y(), hz = b.half_size.z();
  for (std::size_t j = 0; j < n; ++j) {
    const double dx = l.cx[j] - ox, dy = l.cy[j] - oy, dz = l.cz[j] - oz;
    // local = to_space^T (c - centre): row k of the transpose is column k of to_space.
    const double lx = (m00 * dx + m10 * dy) + m20 * dz;
    const double ly = (m01 * dx + m11 * dy) + m21 * dz;
    const double lz = (m02 * dx + m12 * dy) + m22 * dz;
    const double kx = std::min(std::max(lx, -hx), hx), ky = std::min(std::max(ly, -hy), hy),
                 kz = std::min(std::max(lz, -hz), hz);
    const bool outside = kx != lx || ky != ly || kz != lz;
    const double ex = lx - kx, ey = ly - ky, ez = lz - kz;
    const double r = l.r[j];
    const bool near = !((ex * ex + ey * ey) + ez * ez >= r * r);
    // closest = centre + to_space clamped
    const double px = ox + ((m00 * kx + m01 * ky) + m02 * kz);
    const double py = oy + ((m10 * kx + m11 * ky) + m12 * kz);
    const double pz = oz + (m20 * kx + (m21 * ky + m22 * kz));
    const double gx = l.cx[j] - px, gy = l.cy[j] - py, gz = l.cz[j] - pz;
    const double dist = std::sqrt((gx * gx + gy * gy) + gz * gz);
    const bool centred = dist > 1e-12 * r;  // else the fallback normal, +z
    l.nx[j] = centred ? gx / dist : 0.0;
    l.ny[j] = centred ? gy / dist : 0.0;
    l.nz[j] = centred ? gz / dist : 1.0;
    l.overlap[j] = r - dist;
    l.outside[j] = outside;
    l.hit[j] = outside && near && !(dist >= r);
  }
}

}  // namespace

void spheres_wall_contacts(std::span<const Vec3> centers, std::span<const double> radii, const body::Wall& wall,
                           const TriangleGrid* grid, std::vector<std::pair<std::uint32_t, WallHit>>& out) {
  thread_local std::vector<WallHit> hits;
  if (const auto* box = std::get_if<body::SolidBoxWall>(&wall.geometry)) {
    // A clump lying on a plate touches it with most of its spheres: they are tested side by side.
    const BoxFrame frame(*box);
    BoxLanes l;
    for (std::size_t begin = 0; begin < centers.size(); begin += kBoxLanes) {
      const std::size_t n = std::min(kBoxLanes, centers.size() - begin);
      for (std::size_t j = 0; j < n; ++j) {
        const Vec3& c = centers[begin + j];
        l.cx[j] = c.x(), l.cy[j] = c.y(), l.cz[j] = c.z(), l.r[j] = radii[begin + j];
      }
      box_lanes(l, n, frame);
      for (std::size_t j = 0; j < n; ++j) {
        const auto s = static_cast<std::uint32_t>(begin + j);
        if (l.hit[j]) {
          out.emplace_back(s, WallHit{0, Vec3(l.nx[j], l.ny[j], l.nz[j]), l.overlap[j]});
        } else if (!l.outside[j]) {  // a centre inside the box: box_contact's own branch
          hits.clear();
          box_contact(centers[s], radii[s], frame, hits);
          for (const WallHit& h : hits) out.emplace_back(s, h);
        }
      }
    }
    return;
  }
  for (std::uint32_t s = 0; s < centers.size(); ++s) {
    hits.clear();
    sphere_wall_contacts(centers[s], radii[s], wall, grid, hits);
    for (const WallHit& h : hits) out.emplace_back(s, h);
  }
}

}  // namespace cordem::contact
