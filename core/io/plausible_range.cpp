#include "core/io/plausible_range.hpp"

#include <cmath>
#include <cstdio>

namespace sd {

bool plausibleSample(const ImuSample& s, bool rates, double dt_s, const PlausibleRange& range, std::string& why) {
  char buf[200];
  if (!(std::abs(s.time_s) <= range.max_abs_time_s)) {
    std::snprintf(buf, sizeof buf, "implausible time %.6g s (beyond %.3g s)", s.time_s, range.max_abs_time_s);
    why = buf;
    return false;
  }
  Eigen::Vector3d w = s.gyro_rad_s, f = s.accel_m_s2;
  if (!rates) {
    if (!(dt_s > 0.0)) return true;
    w = s.dtheta_rad / dt_s;
    f = s.dvel_m_s / dt_s;
  }
  const double wmax = w.cwiseAbs().maxCoeff(), fmax = f.cwiseAbs().maxCoeff();
  if (!(wmax <= range.max_rate_rad_s)) {
    // In rad/s: 1e308 rad/s in deg/s would print as inf.
    std::snprintf(buf, sizeof buf, "implausible angular rate %.3g rad/s (no IMU reads beyond %.3g deg/s)", wmax,
                  range.max_rate_rad_s * 57.29577951308232);
    why = buf;
    return false;
  }
  if (!(fmax <= range.max_accel_m_s2)) {
    std::snprintf(buf, sizeof buf, "implausible acceleration %.3g m/s^2 (no IMU reads beyond %.3g m/s^2)", fmax,
                  range.max_accel_m_s2);
    why = buf;
    return false;
  }
  return true;
}

}  // namespace sd
