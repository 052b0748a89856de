#include "core/io/reader_factory.hpp"

#include "core/io/output_file.hpp"
#include "core/io/run_format.hpp"
#include "core/io/run_reader.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "core/io/csv_reader.hpp"
#include "core/io/dmu_file_reader.hpp"
#include "core/io/gyroview_reader.hpp"
#include "core/io/increments_reader.hpp"
#include "core/io/input_spool.hpp"
#include "core/io/text_fields.hpp"

namespace sd {

std::vector<std::string> readerFormatNames() { return {"auto", "gyroview", "csv", "increments", "dmu", "run"}; }

namespace {
constexpr std::size_t kSniffBytes = 1u << 16;

// Two back-to-back packets with valid checksums within the first bytes: a DMU stream.
bool looksLikeDmu(const std::string& head) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(head.data());
  for (std::size_t i = 0; i + 2 * dmu::kPacketSize <= head.size() && i < 4 * dmu::kPacketSize; ++i) {
    if (dmu::isValidPacket(b + i) && dmu::isValidPacket(b + i + dmu::kPacketSize)) return true;
  }
  return false;
}

// Number of fields of a data row, else 0. A data row starts with a number and is mostly numbers: a
// published log may carry text cells in columns this product ignores (rostopic's frame_id).
std::size_t numericFields(std::string_view line) {
  constexpr std::size_t kMax = 256;
  std::string_view f[kMax];
  const std::size_t n = text::splitFields(text::trim(line), f, kMax);
  if (n == 0 || n > kMax) return 0;
  double v;
  std::size_t numbers = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (text::parseDouble(f[i], v) == text::NumberStatus::NotANumber) {
      if (i == 0) return 0;
    } else {
      ++numbers;
    }
  }
  return 2 * numbers > n ? n : 0;
}
}  // namespace

std::string detectFormat(const std::string& path, std::string& error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    error = path + ": cannot open file: " + std::strerror(errno);
    return {};
  }
  std::string head(kSniffBytes, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  if (head.empty()) {
    error = path + ": empty file";
    return {};
  }
  if (looksLikeDmu(head)) return "dmu";
  for (unsigned char c : head) {
    if (c == 0 || c == 0xFF) {
      error = path + ": binary data without two consecutive DMU packets at the start; use --format dmu to decode it anyway";
      return {};
    }
  }
  // Text: find the first data row (all fields numeric) and what precedes it.
  std::size_t pos = 0, line_no = 0, fields = 0;
  bool text_line_before = false;
  std::vector<std::string> text_lines;
  std::string comment;
  while (pos < head.size()) {
    std::size_t end = head.find('\n', pos);
    if (end == std::string::npos) end = head.size();
    const std::string_view line = text::trim(std::string_view(head).substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    if (line.empty()) continue;
    if (line.front() == '#') {
      comment = std::string(line);
      continue;
    }
    fields = numericFields(line);
    if (fields > 0) break;
    text_line_before = true;
    text_lines.emplace_back(line);
    if (text_lines.size() > 2) text_lines.erase(text_lines.begin());
  }
  if (fields == 0) {
    error = path + ": cannot tell the format: no numeric data row in the first " + std::to_string(head.size()) +
            " bytes; use --format gyroview, csv, increments or dmu";
    return {};
  }
  // GyroView: exactly 8 header lines, then 9 or 10 numeric columns.
  if (line_no == kGyroViewHeaderLines + 1 && (fields == 9 || fields == 10)) return "gyroview";
  // A header naming the columns (a text line, or the comment line just before the data) makes it csv;
  // seven numeric columns under comments only are the increments layout.
  // Time is optional here: a header naming the sensor columns is csv whether or not it has a time
  // column (the reader then asks for the sample rate).
  ColumnMap map;
  std::string why;
  UnitOverrides detect_units;
  detect_units.time_optional = true;
  const std::vector<std::string> names =
      !text_lines.empty() ? headerNames(text_lines) : comment.empty() ? std::vector<std::string>{} : splitHeader(comment);
  if (!names.empty() && mapColumns(names, detect_units, units::kStandardGravity_m_s2, map, why)) {
    if (map.columns.size() == fields) return "csv";
    why = "the header has " + std::to_string(map.columns.size()) + " columns, the data " + std::to_string(fields);
  }
  if (fields == 7 && !text_line_before) return "increments";
  error = path + ": cannot tell the format: the first data row (line " + std::to_string(line_no) + ") has " +
          std::to_string(fields) + " numeric columns" +
          (names.empty() ? std::string(" and no header") : ", header not recognised (" + why + ")") +
          "; use --format gyroview (8 header lines, 9-10 columns), increments (7 columns), or csv with --columns";
  return {};
}

std::unique_ptr<SampleReader> openReader(const std::string& input, const ReaderOptions& options,
                                         std::string& error) {
  // A pipe or FIFO is copied whole first: detection and the header scan would otherwise eat its start.
  InputSpool spool;
  if (!spoolInput(input, spool, error)) return nullptr;
  const std::string& path = spool.read_path;
  auto named = [&](std::string message) {
    if (!spool.spooled()) return message;
    for (std::size_t at = message.find(path); at != std::string::npos; at = message.find(path, at + input.size()))
      message.replace(at, path.size(), input);
    return message;
  };
  std::optional<Eigen::Matrix3d> C_body_sensor;
  if (!options.axes.empty()) {
    C_body_sensor = parseAxesSpec(options.axes, error);
    if (!C_body_sensor) return nullptr;
  }
  auto withAxes = [&](std::unique_ptr<SampleReader> r) {
    if (r && C_body_sensor) r->setAxes(*C_body_sensor);
    return r;
  };
  std::string format = options.format;
  // A recorded run is a folder (docs/run-format.md); its samples are read back losslessly.
  if (format == "run" || (format == "auto" && isRunFolder(path))) {
    // Its samples are in body axes already (the recorder applied the source's map; run.json names it),
    // as the window reads it: a second map would turn them again.
    if (C_body_sensor) {
      error = named(path) + ": a run folder's samples are in body axes already (its run.json names the map "
              "they were recorded with); --axes maps a sensor file";
      return nullptr;
    }
    return openRunReader(path, error, options.policy);
  }
  // The system's reason before any reader guesses (a directory would read as an empty file).
  if (const std::string why = unreadableReason(path); !why.empty()) {
    error = path + (why == "is a directory" ? ": is a directory, not a run folder (no run.json in it)" : ": cannot open: " + why);
    return nullptr;
  }
  if (format == "auto") {
    format = detectFormat(path, error);
    if (format.empty()) {
      error = named(error);
      return nullptr;
    }
  }
  std::unique_ptr<SampleReader> reader;
  if (format == "increments") {
    auto r = std::make_unique<IncrementsReader>(path, options.policy);
    r->setRange(options.range);
    reader = std::move(r);
  } else if (format == "gyroview") {
    GyroViewOptions o;
    o.g_m_s2 = options.g_m_s2;
    o.negate_accel = accelNegated(options.accel_sign, true);
    o.policy = options.policy;
    o.range = options.range;
    reader = std::make_unique<GyroViewReader>(path, o);
  } else if (format == "csv") {
    CsvOptions o;
    o.policy = options.policy;
    o.g_m_s2 = options.g_m_s2;
    o.negate_accel = accelNegated(options.accel_sign, false);
    o.columns = options.columns;
    o.units.time = options.time_unit;
    o.units.gyro = options.gyro_unit;
    o.units.accel = options.accel_unit;
    o.sample_rate_hz = options.sample_rate_hz;
    o.range = options.range;
    reader = std::make_unique<CsvReader>(path, o);
  } else if (format == "dmu") {
    DmuDecoder::Options d;
    d.rate_range_deg_s = options.rate_range_deg_s;
    d.accel_range_g = options.accel_range_g;
    d.negate_accel = accelNegated(options.accel_sign, true);
    d.nominal_rate_hz = options.nominal_rate_hz;
    d.g_m_s2 = options.g_m_s2;
    reader = std::make_unique<DmuFileReader>(path, d, options.policy);
  } else {
    error = "unknown format '" + format + "' (known: gyroview, csv, increments, dmu, auto)";
    return nullptr;
  }
  // A file that cannot even start (missing, unusable header) fails here with its message.
  if (spool.spooled()) reader->adoptSpool(spool.keep_alive, input);
  if (reader->stoppedOnError() && !reader->problems().empty()) {
    error = reader->problems().kept()[0].message();
    return nullptr;
  }
  return withAxes(std::move(reader));
}

}  // namespace sd
