#pragma once
// Physical plausibility of one sample, shared by every text source (the file readers through
// TextSampleReader, the live text source through TextStreamDecoder): a row beyond these is a bad row,
// not data. A 1e308 deg/s reading would turn a whole solution into NaN, and 1e308 g overflows to inf
// in the unit conversion.

#include <string>

#include "core/nav/imu_sample.hpp"

namespace sd {

// Values no real IMU reports. Tactical and consumer units saturate near 2000 deg/s and 16-200 g.
struct PlausibleRange {
  double max_rate_rad_s = 1745.3292519943295;  // 1e5 deg/s
  double max_accel_m_s2 = 1e4;                 // about 1000 g
  double max_abs_time_s = 1e11;                // 3000 years: epoch times in s (1.7e9) and ns-based fit
};

// False with `why` when the time or a reading is beyond `range` or not finite. `rates`: the sample
// carries gyro_rad_s / accel_m_s2; otherwise increments, checked as increment / dt_s (skipped while
// dt_s is unknown, <= 0: the caller checks the row again once its interval is known).
bool plausibleSample(const ImuSample& s, bool rates, double dt_s, const PlausibleRange& range, std::string& why);

}  // namespace sd
