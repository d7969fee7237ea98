#include "tests/support/geodesic_oracle.hpp"

#include <cmath>

namespace shipauto::test {

bool vincenty_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg, double& distance_m,
                      double& azimuth_deg) {
  const double a = 6378137.0, f = 1 / 298.257223563, b = a * (1 - f);
  const double d2r = M_PI / 180.0;
  const double L = (lon2_deg - lon1_deg) * d2r;
  const double U1 = std::atan((1 - f) * std::tan(lat1_deg * d2r));
  const double U2 = std::atan((1 - f) * std::tan(lat2_deg * d2r));
  const double sinU1 = std::sin(U1), cosU1 = std::cos(U1), sinU2 = std::sin(U2), cosU2 = std::cos(U2);
  double lambda = L, sin_sigma = 0, cos_sigma = 0, sigma = 0, cos2_alpha = 0, cos_2sm = 0;
  for (int i = 0; i < 200; ++i) {
    const double sin_l = std::sin(lambda), cos_l = std::cos(lambda);
    sin_sigma = std::sqrt(std::pow(cosU2 * sin_l, 2) + std::pow(cosU1 * sinU2 - sinU1 * cosU2 * cos_l, 2));
    if (sin_sigma == 0) {
      distance_m = 0;
      azimuth_deg = 0;
      return true;
    }
    cos_sigma = sinU1 * sinU2 + cosU1 * cosU2 * cos_l;
    sigma = std::atan2(sin_sigma, cos_sigma);
    const double sin_alpha = cosU1 * cosU2 * sin_l / sin_sigma;
    cos2_alpha = 1 - sin_alpha * sin_alpha;
    cos_2sm = cos2_alpha != 0 ? cos_sigma - 2 * sinU1 * sinU2 / cos2_alpha : 0;
    const double C = f / 16 * cos2_alpha * (4 + f * (4 - 3 * cos2_alpha));
    const double prev = lambda;
    lambda = L + (1 - C) * f * sin_alpha *
                     (sigma + C * sin_sigma * (cos_2sm + C * cos_sigma * (-1 + 2 * cos_2sm * cos_2sm)));
    if (std::abs(lambda - prev) < 1e-13) {
      const double u2 = cos2_alpha * (a * a - b * b) / (b * b);
      const double A = 1 + u2 / 16384 * (4096 + u2 * (-768 + u2 * (320 - 175 * u2)));
      const double B = u2 / 1024 * (256 + u2 * (-128 + u2 * (74 - 47 * u2)));
      const double ds =
          B * sin_sigma *
          (cos_2sm + B / 4 *
                         (cos_sigma * (-1 + 2 * cos_2sm * cos_2sm) -
                          B / 6 * cos_2sm * (-3 + 4 * sin_sigma * sin_sigma) * (-3 + 4 * cos_2sm * cos_2sm)));
      distance_m = b * A * (sigma - ds);
      const double sl = std::sin(lambda), cl = std::cos(lambda);
      azimuth_deg = std::atan2(cosU2 * sl, cosU1 * sinU2 - sinU1 * cosU2 * cl) / d2r;
      if (azimuth_deg < 0) azimuth_deg += 360;
      return true;
    }
  }
  return false;
}

}  // namespace shipauto::test
