#include "core/io/text_line_parser.hpp"

#include <cmath>

#include "core/io/text_fields.hpp"

namespace sd {

namespace {
constexpr std::size_t kMaxColumns = 256;
}

bool TextLineParser::setColumns(const std::vector<std::string>& names, UnitOverrides units, double g_m_s2,
                                double sample_rate_hz, std::string& error) {
  fields_ = 0;
  if (names.empty() || names.size() > kMaxColumns) {
    error = names.empty() ? "no column names" : "more than " + std::to_string(kMaxColumns) + " columns";
    return false;
  }
  units.time_optional = units.time_optional || sample_rate_hz > 0.0;
  if (!mapColumns(names, units, g_m_s2, map_, error)) return false;
  fields_ = map_.columns.size();
  return true;
}

TextLineParser::Result TextLineParser::parse(std::string_view t, ImuSample& s, std::string& reason) const {
  if (t.empty() || t.front() == '#') return Result::Skip;
  std::string_view f[kMaxColumns];
  const std::size_t n = text::splitFields(t, f, kMaxColumns);
  if (n != fields_) {
    reason = "expected " + std::to_string(fields_) + " columns as in the header, found " + std::to_string(n);
    return Result::Bad;
  }
  auto number = [&](int c, double& v, bool allow_nan) {
    const auto st = text::parseDouble(f[c], v);
    if (st == text::NumberStatus::Ok || (allow_nan && st == text::NumberStatus::NotFinite && std::isnan(v))) {
      v *= map_.columns[static_cast<std::size_t>(c)].to_si;
      return true;
    }
    reason = "column " + std::to_string(c + 1) +
             (st == text::NumberStatus::NotFinite ? ": non-finite value '" : ": not a number: '") + text::echo(f[c]);
    return false;
  };
  double v[7] = {0, 0, 0, 0, 0, 0, 0};
  // The stamp, or the counter that stands for it (text_sample_reader.hpp, TimeBase).
  const int time_column = map_.time >= 0 ? map_.time : map_.counter;
  if (time_column >= 0 && !number(time_column, v[0], false)) return Result::Bad;
  if (map_.time_nanos >= 0 && map_.time >= 0) {
    double nanos = 0.0;
    if (!number(map_.time_nanos, nanos, false)) return Result::Bad;
    v[0] += nanos;
  }
  for (int i = 0; i < 3; ++i) {
    if (!number(map_.angular[static_cast<std::size_t>(i)], v[1 + i], false)) return Result::Bad;
  }
  for (int i = 0; i < 3; ++i) {
    if (!number(map_.linear[static_cast<std::size_t>(i)], v[4 + i], false)) return Result::Bad;
  }
  s.time_s = v[0];
  const Eigen::Vector3d ang(v[1], v[2], v[3]), lin = accel_sign_ * Eigen::Vector3d(v[4], v[5], v[6]);
  if (map_.rates) {
    s.gyro_rad_s = ang;
    s.accel_m_s2 = lin;
  } else {
    s.dtheta_rad = ang;
    s.dvel_m_s = lin;
  }
  if (map_.temperature >= 0 && !number(map_.temperature, s.temperature_c, true)) return Result::Bad;
  if (map_.flags >= 0) {
    double fl = 0;
    if (!number(map_.flags, fl, false)) return Result::Bad;
    // Only the event flags travel through a file; rates/raw validity is the reader's to say.
    constexpr std::uint32_t kEvents = sample_flags::kGap | sample_flags::kChecksumRecovered |
                                      sample_flags::kOutOfOrder | sample_flags::kHostTime;
    s.flags = fl >= 0 && fl < 4294967296.0 ? static_cast<std::uint32_t>(fl) & kEvents : 0;
  }
  return Result::Data;
}

}  // namespace sd
