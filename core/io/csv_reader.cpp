#include "core/io/csv_reader.hpp"

#include <cmath>

#include "core/io/text_fields.hpp"

namespace sd {

namespace {
constexpr std::size_t kMaxColumns = 256;

bool isNumber(std::string_view f) {
  double v;
  return text::parseDouble(f, v) != text::NumberStatus::NotANumber;
}
}  // namespace

CsvReader::CsvReader(const std::string& path, const CsvOptions& options)
    : TextSampleReader(path, options.policy), accel_sign_(options.negate_accel ? -1.0 : 1.0) {
  if (stoppedOnError()) return;
  readHeader(path, options);
  if (stoppedOnError()) return;
  setRatesFormat(map_.rates);
  enableSignCheck(options.negate_accel, options.g_m_s2);
  setPlausibleRange(options.range);
  if (options.sample_rate_hz > 0.0) {
    if (map_.time < 0 && map_.counter >= 0) setTimeBase(TimeBase::Counter, options.sample_rate_hz);
    else if (map_.time < 0) setTimeBase(TimeBase::Index, options.sample_rate_hz);
    else if (stampsTooRough(path, options.sample_rate_hz)) setTimeBase(TimeBase::Index, options.sample_rate_hz, true);
  }
  for (const auto& name : map_.ignored) warn({path, data_line_ > 1 ? data_line_ - 1 : 0, 0, "column '" + name + "' ignored"});
}

// Scans the lines before the first data row for the header: the last non-comment text line, else the
// last comment line if it has as many fields as the data.
void CsvReader::readHeader(const std::string& path, const CsvOptions& options) {
  LineReader peek(path);
  std::string_view line;
  std::vector<std::string> text_lines;
  std::string comment;
  std::uint64_t header_line = 0, comment_line = 0;
  std::size_t data_fields = 0;
  std::string_view f[kMaxColumns];
  while (peek.next(line)) {
    const std::string_view t = text::trim(line);
    if (t.empty()) continue;
    if (t.front() == '#') {
      comment = std::string(t);
      comment_line = peek.lineNumber();
      continue;
    }
    const std::size_t n = text::splitFields(t, f, kMaxColumns);
    if (isNumber(f[0])) {
      data_line_ = peek.lineNumber();
      data_fields = n;
      break;
    }
    text_lines.emplace_back(t);
    if (text_lines.size() > 2) text_lines.erase(text_lines.begin());
    header_line = peek.lineNumber();
    if (peek.lineNumber() > 1000) break;
  }
  std::vector<std::string> names;
  std::uint64_t at = header_line;
  if (!options.columns.empty()) {
    names = splitHeader(options.columns);
  } else if (!text_lines.empty()) {
    names = headerNames(text_lines);
  } else if (!comment.empty() && splitHeader(comment).size() == data_fields) {
    names = splitHeader(comment);
    at = comment_line;
  }
  if (data_line_ == 0) {
    problems_.add({path, 0, 0, "no data rows (a numeric first column) found"});
    stopped_on_error_ = true;
    return;
  }
  if (names.empty()) {
    problems_.add({path, data_line_, 0,
                   "no column header before the first data row: name the columns with --columns (e.g. "
                   "time_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2)"});
    stopped_on_error_ = true;
    return;
  }
  std::string error;
  if (names.size() > kMaxColumns) {
    problems_.add({path, at, 0, "more than " + std::to_string(kMaxColumns) + " columns"});
    stopped_on_error_ = true;
    return;
  }
  UnitOverrides units = options.units;
  units.time_optional = units.time_optional || options.sample_rate_hz > 0.0;
  if (!mapColumns(names, units, options.g_m_s2, map_, error)) {
    problems_.add({path, options.columns.empty() ? at : 0, 0, (options.columns.empty() ? "" : "--columns: ") + error});
    stopped_on_error_ = true;
  }
}

bool CsvReader::stampsTooRough(const std::string& path, double rate_hz) {
  LineReader peek(path);
  std::string_view line;
  std::string_view f[kMaxColumns];
  const double nominal = 1.0 / rate_hz;
  std::size_t steps = 0, rough = 0;
  double prev = 0.0;
  bool have_prev = false;
  while (steps < 10000 && peek.next(line)) {
    if (peek.lineNumber() < data_line_) continue;
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::size_t n = text::splitFields(t, f, kMaxColumns);
    double v = 0.0;
    if (n != map_.columns.size() || text::parseDouble(f[map_.time], v) != text::NumberStatus::Ok) continue;
    v *= map_.columns[static_cast<std::size_t>(map_.time)].to_si;
    if (have_prev) {
      ++steps;
      const double step = v - prev;
      if (!(step > 0.0) || std::abs(step - nominal) > 0.1 * nominal) ++rough;
    }
    prev = v;
    have_prev = true;
  }
  return steps > 0 && static_cast<double>(rough) > 0.01 * static_cast<double>(steps);
}

TextSampleReader::Row CsvReader::parseLine(std::string_view line, ImuSample& s, std::string& reason) {
  if (lines_.lineNumber() < data_line_) return Row::Skip;
  const std::string_view t = text::trim(line);
  if (t.empty() || t.front() == '#') return Row::Skip;
  std::string_view f[kMaxColumns];
  const std::size_t n = text::splitFields(t, f, kMaxColumns);
  if (n != map_.columns.size()) {
    reason = "expected " + std::to_string(map_.columns.size()) + " columns as in the header, found " + std::to_string(n);
    return Row::Bad;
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
  if (time_column >= 0 && !number(time_column, v[0], false)) return Row::Bad;
  for (int i = 0; i < 3; ++i) {
    if (!number(map_.angular[static_cast<std::size_t>(i)], v[1 + i], false)) return Row::Bad;
  }
  for (int i = 0; i < 3; ++i) {
    if (!number(map_.linear[static_cast<std::size_t>(i)], v[4 + i], false)) return Row::Bad;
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
  if (map_.temperature >= 0 && !number(map_.temperature, s.temperature_c, true)) return Row::Bad;
  if (map_.flags >= 0) {
    double fl = 0;
    if (!number(map_.flags, fl, false)) return Row::Bad;
    // Only the event flags travel through a file; rates/raw validity is the reader's to say.
    constexpr std::uint32_t kEvents = sample_flags::kGap | sample_flags::kChecksumRecovered |
                                      sample_flags::kOutOfOrder | sample_flags::kHostTime;
    s.flags = fl >= 0 && fl < 4294967296.0 ? static_cast<std::uint32_t>(fl) & kEvents : 0;
  }
  return Row::Data;
}

}  // namespace sd
