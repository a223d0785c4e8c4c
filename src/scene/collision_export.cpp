// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "scene/collision_export.hpp"

#include "core/atomic_file.hpp"
#include "io/csv.hpp"
#include "scene/frames.hpp"
#include "scene/recorder.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace cordem::scene {

namespace {

// The grain under the template name the export's body_properties.csv gives it.
geometry::ClumpTemplate export_grain(const CollisionTestResult& result) {
  if (!result.grain) throw std::logic_error("collision export: the result has no grain template");
  geometry::ClumpTemplate grain = *result.grain;
  grain.name = "grain";
  return grain;
}

// The grains' path over the record: what the pictures frame.
ViewRegion collision_region(const CollisionTestResult& result) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  const double r = result.grain->bounding_radius;
  for (const auto& s : result.record.samples)
    for (const auto& b : s.body) {
      lo = lo.cwiseMin(b.position - Vec3::Constant(r));
      hi = hi.cwiseMax(b.position + Vec3::Constant(r));
    }
  ViewRegion region;
  if (lo.x() > hi.x()) return region;
  region.centre = 0.5 * (lo + hi);
  region.half_extent = 0.75 * (hi - lo).maxCoeff();
  return region;
}

}  // namespace

void write_collision_export(const CollisionTestResult& result, const std::filesystem::path& dir) {
  const auto& rec = result.record;
  const geometry::ClumpTemplate grain = export_grain(result);
  std::vector<BodyPropertiesRow> props;
  for (const auto& b : rec.body)
    props.push_back({b.id, grain.name, result.grain_material, b.mass, b.principal_moments, grain.bounding_radius});
  std::string bodies = std::string(kBodiesHeader) + "\n";
  std::string contacts = std::string(kContactsHeader) + "\n";
  for (std::size_t i = 0; i < rec.samples.size(); ++i) {
    const auto& s = rec.samples[i];
    const std::string t = io::format_double(s.time);
    for (int k = 0; k < 2; ++k) {
      const auto& b = s.body[k];
      bodies += bodies_csv_line(t, {rec.body[k].id, b.position, b.orientation, b.velocity, b.angular_velocity,
                                    analysis::translational_energy(rec, s, k), analysis::rotational_energy(rec, s, k)});
    }
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const auto& p = s.contacts[c];
      const auto& x = result.contact_extras[i][c];
      contacts += contacts_csv_line(t, {rec.body[0].id, rec.body[1].id, x.sphere_1, x.sphere_2, p.point, p.normal,
                                        p.overlap, x.normal_elastic, x.normal_damping, p.tangential_force,
                                        x.relative_velocity});
    }
  }
  write_file_atomic(dir / "body_properties.csv", body_properties_csv(props));
  write_file_atomic(dir / "bodies.csv", bodies);
  write_file_atomic(dir / "contacts.csv", contacts);
  write_scene_geometry(dir, {&grain}, result.walls, collision_region(result));
}

void write_collision_vtk(const CollisionTestResult& result, const std::filesystem::path& dir) {
  const geometry::ClumpTemplate grain = export_grain(result);
  const auto& rec = result.record;
  VtkSeries series(dir, result.walls, collision_region(result));
  for (std::size_t i = 0; i < rec.samples.size(); ++i) {
    const auto& s = rec.samples[i];
    Frame f;
    f.time = s.time;
    for (int k = 0; k < 2; ++k)
      f.bodies.push_back({rec.body[k].id, &grain, s.body[k].position, s.body[k].orientation, s.body[k].velocity,
                          s.body[k].angular_velocity, rec.body[k].mass, analysis::translational_energy(rec, s, k),
                          analysis::rotational_energy(rec, s, k)});
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      const auto& p = s.contacts[c];
      const auto& x = result.contact_extras[i][c];
      f.contacts.push_back({rec.body[0].id, rec.body[1].id, x.sphere_1, x.sphere_2, p.point, p.normal, p.overlap,
                            x.normal_elastic, x.normal_damping, p.tangential_force});
    }
    series.write(f);
  }
  series.finish();
}

}  // namespace cordem::scene
