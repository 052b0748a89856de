#include "core/io/import_preview.hpp"

#include <algorithm>
#include <cmath>

#include "core/io/line_reader.hpp"
#include "core/io/text_fields.hpp"

namespace sd {

namespace {
constexpr std::size_t kMaxColumns = 256;

const char* siUnit(Quantity q) {
  switch (q) {
    case Quantity::Time: return "s";
    case Quantity::Gyro: return "rad/s";
    case Quantity::Accel: return "m/s^2";
    default: return "";
  }
}

// The unit as the header wrote it: the bracket, else a suffix after the stem; empty when none.
std::string unitOf(const std::string& name) {
  const auto open = name.find_first_of("[(");
  if (open == std::string::npos) return {};
  const auto close = name.find_first_of("])", open);
  return name.substr(open + 1, close == std::string::npos ? std::string::npos : close - open - 1);
}
}  // namespace

ImportPreview previewImport(const std::string& path, const ReaderOptions& options) {
  ImportPreview p;
  std::string error;
  {
    auto reader = openReader(path, options, error);
    p.needs_mapping = reader == nullptr;
    p.problem = error;
  }
  std::string detect_error;
  p.format = options.format != "auto" ? options.format : detectFormat(path, detect_error);
  if (p.format.empty()) p.format = "csv";
  if (p.format != "csv") return p;  // only delimited text has columns to map
  // The header lines and the first data rows.
  LineReader lines(path);
  std::string_view line;
  std::vector<std::string> text_lines;
  std::string_view f[kMaxColumns];
  std::vector<std::vector<double>> values;
  while (lines.next(line) && lines.lineNumber() < 2000 && values.size() < 1000) {
    const std::string_view t = text::trim(line);
    if (t.empty() || t.front() == '#') continue;
    const std::size_t n = std::min(text::splitFields(t, f, kMaxColumns), kMaxColumns);
    double v = 0.0;
    if (text::parseDouble(f[0], v) == text::NumberStatus::NotANumber) {
      if (values.empty()) {
        text_lines.emplace_back(t);
        if (text_lines.size() > 2) text_lines.erase(text_lines.begin());
      }
      continue;
    }
    if (p.first_data_line == 0) p.first_data_line = lines.lineNumber();
    std::vector<double> row(n, std::nan(""));
    std::vector<std::string> text_row;
    for (std::size_t i = 0; i < n; ++i) {
      double x = 0.0;
      if (text::parseDouble(f[i], x) == text::NumberStatus::Ok) row[i] = x;
      if (p.rows.size() < 5) text_row.emplace_back(f[i]);
    }
    if (p.rows.size() < 5) p.rows.push_back(std::move(text_row));
    values.push_back(std::move(row));
  }
  if (values.empty()) return p;
  const std::size_t width = values.front().size();
  std::vector<std::string> names =
      !options.columns.empty() ? splitHeader(options.columns) : headerNames(text_lines);
  names.resize(width);
  for (std::size_t c = 0; c < width; ++c)
    if (names[c].empty()) names[c] = "column " + std::to_string(c + 1);
  std::vector<bool> unit_named(width, false);  // by the header or an override
  // Each column alone, so one unmappable column does not hide what the others are.
  UnitOverrides units{options.time_unit, options.gyro_unit, options.accel_unit, true};
  for (std::size_t c = 0; c < width; ++c) {
    ImportColumn col;
    col.name = names[c];
    ColumnMap one;
    std::string why;
    std::vector<std::string> probe(1, names[c]);
    mapColumns(probe, units, options.g_m_s2, one, why);  // fails (no full set) but classifies the column
    if (!one.columns.empty()) {
      col.quantity = one.columns[0].quantity;
      col.axis = one.columns[0].axis;
      unit_named[c] = one.columns[0].has_unit;
    }
    col.unit = unitOf(names[c]);
    if (col.unit.empty()) col.unit = siUnit(col.quantity);
    p.columns.push_back(col);
  }
  // Where the columns map as a whole, that decides (of two clocks, the one the reader takes).
  {
    ColumnMap whole;
    std::string why;
    if (mapColumns(names, units, options.g_m_s2, whole, why) && whole.columns.size() == width)
      for (std::size_t c = 0; c < width; ++c)
        if (whole.columns[c].quantity == Quantity::Ignore) p.columns[c].quantity = Quantity::Ignore;
  }
  // The rate the stamps give (median step), and where gravity lies.
  for (std::size_t c = 0; c < width; ++c) {
    if (p.columns[c].quantity != Quantity::Time) continue;
    std::vector<double> steps;
    for (std::size_t k = 1; k < values.size(); ++k) {
      const double d = values[k][c] - values[k - 1][c];
      if (d > 0.0) steps.push_back(d);
    }
    if (!steps.empty()) {
      std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2), steps.end());
      const double step = steps[steps.size() / 2];
      double to_s = 1.0;
      if (!unit_named[c]) p.columns[c].unit = timeUnitFromStep(step).name;  // as the reader reads it
      if (p.columns[c].unit == "ms") to_s = 1e-3;
      if (p.columns[c].unit == "us") to_s = 1e-6;
      if (p.columns[c].unit == "ns") to_s = 1e-9;
      p.stamp_rate_hz = 1.0 / (step * to_s);
    }
  }
  double mean[3] = {0, 0, 0};
  int have = 0;
  for (std::size_t c = 0; c < width; ++c) {
    if (p.columns[c].quantity != Quantity::Accel) continue;
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& row : values)
      if (c < row.size() && std::isfinite(row[c])) sum += row[c], ++n;
    if (n > 0) mean[p.columns[c].axis] = sum / static_cast<double>(n), ++have;
  }
  if (have == 3) {
    int big = 0;
    for (int i = 1; i < 3; ++i)
      if (std::abs(mean[i]) > std::abs(mean[big])) big = i;
    const double norm = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    if (norm > 0.0 && std::abs(mean[big]) > 0.9 * norm)
      p.gravity_axis = std::string(mean[big] > 0 ? "+" : "-") + "xyz"[big];
  }
  return p;
}

std::string columnsSpec(const std::vector<ImportColumn>& columns, const std::string& time_unit,
                        const std::string& gyro_unit, const std::string& accel_unit) {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c > 0) out += ',';
    const auto& col = columns[c];
    const std::string axis(1, static_cast<char>('x' + col.axis));
    switch (col.quantity) {
      case Quantity::Time: out += "time [" + time_unit + "]"; break;
      case Quantity::Gyro: out += "gyro_" + axis + " [" + gyro_unit + "]"; break;
      case Quantity::Accel: out += "accel_" + axis + " [" + accel_unit + "]"; break;
      case Quantity::Counter: out += "counter"; break;
      case Quantity::Temperature: out += "temperature_c"; break;
      default: out += "-"; break;
    }
  }
  return out;
}

}  // namespace sd
