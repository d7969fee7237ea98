#pragma once

namespace shipauto {

// Defaults of the models (docs/MODELS.md section 1): sea water and standard gravity.
inline constexpr double kSeawaterDensityKgpm3 = 1025.0;
inline constexpr double kGravityMps2 = 9.81;

inline constexpr double kKnotMps = 1852.0 / 3600.0;
inline constexpr double kNauticalMileM = 1852.0;

}  // namespace shipauto
