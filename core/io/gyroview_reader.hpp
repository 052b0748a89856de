#pragma once
// Reader for the ASCII logs of Crossbow's GyroView program (the seed's data, e.g. meter_x_1_back.txt):
// 8 header lines, then whitespace-separated columns
//   time [s]  roll, pitch, yaw rate [deg/s]  ax, ay, az [g]  temperature [deg C]  time counts  [extra]
// (the seed's reader declared one more field than it named: an optional trailing column is ignored).
// Accelerations are Crossbow's, the negative of specific force, so by default f = -(reading) * g.

#include <string>

#include "core/io/sign_check.hpp"
#include "core/io/text_sample_reader.hpp"
#include "core/nav/units.hpp"

namespace sd {

struct GyroViewOptions {
  double g_m_s2 = units::kStandardGravity_m_s2;  // the seed used 9.8
  bool negate_accel = true;                       // Crossbow convention
  ErrorPolicy policy = ErrorPolicy::SkipAndCount;
  PlausibleRange range;
};

inline constexpr int kGyroViewHeaderLines = 8;

class GyroViewReader : public TextSampleReader {
 public:
  GyroViewReader(const std::string& path, const GyroViewOptions& options);

 protected:
  Row parseLine(std::string_view line, ImuSample& s, std::string& reason) override;

 private:
  double accel_scale_;  // m/s^2 of specific force per g of reading
};

}  // namespace sd
