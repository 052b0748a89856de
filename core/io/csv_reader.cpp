#include "core/io/csv_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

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
    : TextSampleReader(path, options.policy) {
  parser_.setNegateAccel(options.negate_accel);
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
  // One line for all of them: a published log has many columns this product does not use.
  if (!map_.ignored.empty()) {
    std::string text = map_.ignored.size() == 1 ? "column '" + map_.ignored[0].substr(0, 200) + "' ignored"
                                                : std::to_string(map_.ignored.size()) + " columns ignored:";
    for (std::size_t i = 0; map_.ignored.size() > 1 && i < map_.ignored.size(); ++i) {
      if (text.size() > 300) {
        text += " ...";
        break;
      }
      text += (i > 0 ? ", '" : " '") + map_.ignored[i].substr(0, 60) + "'";
    }
    warn({path, data_line_ > 1 ? data_line_ - 1 : 0, 0, text});
  }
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
    return;
  }
  // A unit named in the header or forced (--time-unit) has has_unit set.
  if (map_.time >= 0 && map_.time_nanos < 0 && !map_.columns[static_cast<std::size_t>(map_.time)].has_unit)
    guessTimeUnit(path, names[static_cast<std::size_t>(map_.time)]);
  parser_.setMap(map_);
}

std::vector<double> CsvReader::firstStamps(const std::string& path, std::size_t count) const {
  LineReader peek(path);
  std::string_view line;
  std::string_view f[kMaxColumns];
  std::vector<double> stamps;
  while (stamps.size() < count && peek.next(line)) {
    if (peek.lineNumber() < data_line_) continue;
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::size_t n = text::splitFields(t, f, kMaxColumns);
    double v = 0.0;
    if (n != map_.columns.size() || text::parseDouble(f[map_.time], v) != text::NumberStatus::Ok) continue;
    double nanos = 0.0;
    if (map_.time_nanos >= 0 && text::parseDouble(f[map_.time_nanos], nanos) != text::NumberStatus::Ok) continue;
    // In the time column's unit (a split stamp's seconds are seconds).
    stamps.push_back(v + nanos * 1e-9 / map_.columns[static_cast<std::size_t>(map_.time)].to_si);
  }
  return stamps;
}

void CsvReader::guessTimeUnit(const std::string& path, const std::string& name) {
  ColumnSpec& time = map_.columns[static_cast<std::size_t>(map_.time)];
  std::vector<double> steps;
  const std::vector<double> stamps = firstStamps(path, 201);
  for (std::size_t k = 1; k < stamps.size(); ++k)
    if (stamps[k] > stamps[k - 1]) steps.push_back(stamps[k] - stamps[k - 1]);
  if (steps.empty()) return;
  std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
  const double step = steps[steps.size() / 2];
  const TimeUnitGuess g = timeUnitFromStep(step);
  if (g.to_si == 1.0) return;
  time.to_si = g.to_si;
  char text[160];
  std::snprintf(text, sizeof text, " has no unit: its typical step of %.4g reads as %s (%.4g Hz)", step, g.name,
                1.0 / (step * g.to_si));
  warn({path, data_line_ > 1 ? data_line_ - 1 : 0, 0, "time column '" + text::echo(name) + text});
}

bool CsvReader::stampsTooRough(const std::string& path, double rate_hz) {
  const double nominal = 1.0 / rate_hz;
  const double to_si = map_.columns[static_cast<std::size_t>(map_.time)].to_si;
  const std::vector<double> stamps = firstStamps(path, 10001);
  std::size_t rough = 0;
  for (std::size_t k = 1; k < stamps.size(); ++k) {
    const double step = (stamps[k] - stamps[k - 1]) * to_si;
    if (!(step > 0.0) || std::abs(step - nominal) > 0.1 * nominal) ++rough;
  }
  const std::size_t steps = stamps.size() > 1 ? stamps.size() - 1 : 0;
  return steps > 0 && static_cast<double>(rough) > 0.01 * static_cast<double>(steps);
}

TextSampleReader::Row CsvReader::parseLine(std::string_view line, ImuSample& s, std::string& reason) {
  if (lines_.lineNumber() < data_line_) return Row::Skip;
  switch (parser_.parse(text::trim(line), s, reason)) {
    case TextLineParser::Result::Data: return Row::Data;
    case TextLineParser::Result::Skip: return Row::Skip;
    default: return Row::Bad;
  }
}

}  // namespace sd
