#pragma once
// Brute-force quadrature oracle for the restoring moment M_x (seed 000; docs/MODELS.md section 1),
// shared by the unit tests and the benchmark.
//
// Written independently of the product code: it integrates clip(z_w, 0, H)·y across the
// beam directly (wet / dry / submerged parts of the section, long double) and integrates
// that over x by adaptive Gauss–Legendre quadrature, split at the points where the section
// case changes (found by sampling and bisection, not by arcsin). Slow on purpose; test and
// benchmark code only (the product code has no quadrature).
//
// Frames and units as in services/stability_monitor/core/restoring_moment.hpp: x from the
// aft end 0..L, y starboard positive, z up from the keel; SI units, radians.

#include <array>

#include "services/stability_monitor/core/restoring_moment.hpp"

namespace shipauto::test {

// Section cases of docs/MODELS.md section 1 (seed 000, eqs. 5, 10, 16, 23; dry / submerged).
enum SectionCase { kDry, kSubmerged, kBothWet, kSideDeck, kSideBottom, kDeckBottom, kNumCases };

// ∫ clip(w + t y, 0, H) y dy over [−B/2, B/2] [m³], t = tanθ > 0, w the waterline height at
// the centreline; split where z = 0 and z = H.
long double oracle_section(long double w, long double t, long double b, long double h);

// The section case for waterline w at the centreline, t = tanθ > 0.
SectionCase classify(long double w, long double t, long double b, long double h);

struct OracleResult {
  long double moment;                  // M_x [N·m]
  std::array<bool, kNumCases> seen{};  // section cases met along the hull (sampled)
};

// Default accuracy: 1e-15 relative per chunk (the tests' reference level). The benchmark
// passes 1e-9 to time the quadrature at the accuracy asked of the analytical model.
inline constexpr long double kOracleDefaultRelTol = 1e-15L;

// M_x for the profile z_w = T + A sin(kx·x + Δ) + y tanθ, x ∈ [0, L], θ > 0; kx [rad/m] may
// be negative (a profile running the other way). All arithmetic in long double.
OracleResult oracle(const stability::Hull& hull, double heel, double amp, double kx, double phase,
                    const stability::Water& water = {}, long double rel_tol = kOracleDefaultRelTol);

// M_x [N·m] for a WaveProfile (kx = 2π/λ), rounded to double.
double oracle_moment(const stability::Hull& hull, double heel, const stability::WaveProfile& wave,
                     const stability::Water& water = {}, long double rel_tol = kOracleDefaultRelTol);

}  // namespace shipauto::test
