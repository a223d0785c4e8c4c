// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Multi-sphere model of a wedge (dent) maize kernel from its five measured dimensions.
#pragma once

#include "core/types.hpp"
#include "geometry/clump_template.hpp"

#include <string>
#include <vector>

namespace cordem::geometry {

/// The five kernel dimensions of Wang et al. (2020), Fig. 2, in metres. "Lower" is the broad end
/// (crown: W, T), "upper" the narrow end (tip: w, t); see docs/grain.md.
struct WedgeGrainDims {
  double height;           ///< H, along the long axis
  double lower_width;      ///< W, width at the lower (broad) shoulder
  double upper_width;      ///< w, width at the upper (narrow) shoulder
  double lower_thickness;  ///< T, thickness at the lower shoulder
  double upper_thickness;  ///< t, thickness at the upper shoulder
};

/// cordem's default dent kernel (docs/grain.md): H 12.0, W 8.4, w 4.4, T 4.8, t 3.8 mm.
WedgeGrainDims default_wedge_grain_dims();

inline constexpr int kDefaultGrainSpheres = 42;        // Wang et al. 2020, Section 3.1
inline constexpr double kDefaultGrainMinRadius = 1.9e-3;  // m, same source

/// One problem with the generator's inputs; field is "H", "W", "w", "T", "t", "spheres" or "rmin".
struct GrainInputProblem {
  std::string field;
  std::string message;
};

/// Every problem with the inputs (empty when they are valid): dimensions positive and finite,
/// w <= W, t <= T (the kernel narrows towards the upper end), W >= T and w >= t (width is the larger
/// cross dimension), H > (T + t) / 2 (room for the two end rows), t >= 2 rmin (the thinnest sphere
/// fits), spheres >= 4 (two rows of two mark the four shoulder corners) and at most kMaxUnionSpheres, rmin > 0.
std::vector<GrainInputProblem> validate_wedge_grain(const WedgeGrainDims& dims, int spheres, double rmin);

/// Sphere centres and radii of the wedge grain in its generation frame (x from the lower end at 0 to
/// the upper end at H, y across the width, z through the thickness); throws std::invalid_argument
/// listing every problem of validate_wedge_grain.
void wedge_grain_spheres(const WedgeGrainDims& dims, int spheres, double rmin, std::vector<Vec3>& centers,
                         std::vector<double>& radii);

/// The wedge grain as a clump template (principal frame: axis 1 along the height, pointing from the
/// lower to the upper end; axis 2 across the width; axis 3 through the thickness).
ClumpTemplate wedge_maize_grain(const WedgeGrainDims& dims, int spheres = kDefaultGrainSpheres,
                                double rmin = kDefaultGrainMinRadius);

}  // namespace cordem::geometry
