#pragma once

namespace shipauto::test {

// Vincenty's inverse formula on the WGS-84 ellipsoid (T. Vincenty, Survey Review 1975): the
// geodesic distance (m) and the initial azimuth (deg clockwise from north) from point 1 to
// point 2. An independent oracle for the sensor bridge's local plane. False when it does not
// converge (nearly antipodal points; never in these tests).
bool vincenty_inverse(double lat1_deg, double lon1_deg, double lat2_deg, double lon2_deg, double& distance_m,
                      double& azimuth_deg);

}  // namespace shipauto::test
