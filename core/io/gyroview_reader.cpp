#include "core/io/gyroview_reader.hpp"

#include <cmath>

#include "core/io/text_fields.hpp"

namespace sd {

GyroViewReader::GyroViewReader(const std::string& path, const GyroViewOptions& options)
    : TextSampleReader(path, options.policy),
      accel_scale_((options.negate_accel ? -1.0 : 1.0) * options.g_m_s2) {
  setRatesFormat(true);
  setPlausibleRange(options.range);
  enableSignCheck(options.negate_accel, options.g_m_s2);
}

TextSampleReader::Row GyroViewReader::parseLine(std::string_view line, ImuSample& s, std::string& reason) {
  if (lines_.lineNumber() <= kGyroViewHeaderLines) return Row::Skip;
  const std::string_view t = text::trim(line);
  if (t.empty()) return Row::Skip;
  double v[11];
  const text::NumberRow row = text::parseNumberRow(t, v, 11);
  if (row.fields != 9 && row.fields != 10) {
    reason = "expected 9 or 10 columns (time [s], 3 rates [deg/s], 3 accelerations [g], temperature, time counts, "
             "optional extra), found " + std::to_string(row.fields);
    return Row::Bad;
  }
  if (row.bad < 9) {  // the optional extra column is not looked at
    reason = "column " + std::to_string(row.bad + 1) +
             (row.status == text::NumberStatus::NotFinite ? ": non-finite value '" : ": not a number: '") +
             text::echo(row.bad_text);
    return Row::Bad;
  }
  s.time_s = v[0];
  constexpr double k = units::kRadPerDeg;
  s.gyro_rad_s = {v[1] * k, v[2] * k, v[3] * k};
  s.accel_m_s2 = {v[4] * accel_scale_, v[5] * accel_scale_, v[6] * accel_scale_};
  s.temperature_c = v[7];
  s.raw[7] = std::abs(v[8]) < 2e9 ? static_cast<std::int32_t>(std::lround(v[8])) : 0;  // time counts, kept as is
  return Row::Data;
}

}  // namespace sd
