#include "core/io/export_run.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/io/nav_csv_writer.hpp"
#include "core/io/output_file.hpp"
#include "core/nav/units.hpp"

namespace sd {

namespace {

enum Col {
  kHostTime, kTime, kDt, kGap, kLat, kLon, kHeight, kVelN, kVelE, kVelD, kRoll, kPitch, kYaw,
  kSigN, kSigE, kSigD, kSigYaw, kCorrNe, kStationary, kZupt, kStatistic, kThreshold,
  kGyroX, kGyroY, kGyroZ, kAccelX, kAccelY, kAccelZ, kTemperature, kEvent, kColumnCount
};

const std::vector<std::string> kNames = {
    "host_time_s", "time_s", "dt_s", "gap_s", "lat_deg", "lon_deg", "height_m", "vel_n_m_s", "vel_e_m_s", "vel_d_m_s",
    "roll_deg", "pitch_deg", "yaw_deg", "sigma_n_m", "sigma_e_m", "sigma_d_m", "sigma_yaw_deg", "corr_ne", "stationary_flag",
    "zupt_flag", "detector_statistic", "detector_threshold", "gyro_x_rad_s", "gyro_y_rad_s", "gyro_z_rad_s",
    "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2", "temperature_c", "event"};

// Percent-encoding (RFC 3986 style) of the characters that split a field in delimited-text readers
// (blanks, ',', ';'), of '%' itself, quotes and control characters: "stop, then go" ->
// "stop%2C%20then%20go"; urllib.parse.unquote or decodeEventLabel gives the label back.
std::string encodeLabel(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x21 || c == ',' || c == ';' || c == '%' || c == '"' || c == '\'' || u == 0x7F) {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", static_cast<unsigned>(u));
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

// Comment lines only lose their line breaks.
std::string oneLine(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

void appendNumber(std::string& line, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  line.append(buf, r.ptr);
}

}  // namespace

bool readRunJson(const std::string& path, RunJsonContent& out, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string why;
  if (!parseJson(ss.str(), out.root, why)) {
    error = path + ": " + why;
    return false;
  }
  if (out.root.type != JsonValue::Type::Object) {
    error = path + ": not a JSON object";
    return false;
  }
  if (const JsonValue* a = out.root.find("annotations"); a && a->type == JsonValue::Type::Array) {
    for (std::size_t i = 0; i < a->items.size(); ++i) {
      const JsonValue& item = a->items[i];
      const double start = item.numberOr("time_s", item.numberOr("start_s", std::nan("")));
      const double end = item.numberOr("end_s", start);
      if (item.type != JsonValue::Type::Object || !std::isfinite(start) || !std::isfinite(end) || end < start) {
        error = path + ": annotations[" + std::to_string(i) + "]: needs a finite time_s (or start_s <= end_s)";
        return false;
      }
      out.annotations.push_back({start, end, item.stringOr("text", item.stringOr("label", ""))});
    }
  }
  if (const JsonValue* init = out.root.find("initial"); init && init->type == JsonValue::Type::Object) {
    out.has_initial = init->find("lat_deg") && init->find("lon_deg");
    out.lat_deg = init->numberOr("lat_deg", 0.0);
    out.lon_deg = init->numberOr("lon_deg", 0.0);
    out.height_m = init->numberOr("height_m", 0.0);
    if (const JsonValue* v = init->find("vel_n_m_s"); v && v->type == JsonValue::Type::Array && v->items.size() == 3) {
      for (int k = 0; k < 3; ++k) out.vel_n_m_s[k] = v->items[static_cast<std::size_t>(k)].number;
    }
    out.roll_deg = init->numberOr("roll_deg", 0.0);
    out.pitch_deg = init->numberOr("pitch_deg", 0.0);
    out.yaw_deg = init->numberOr("yaw_deg", 0.0);
  }
  return true;
}

std::vector<std::string> assignEvents(const std::vector<double>& t, const std::vector<ExportAnnotation>& annotations) {
  std::vector<std::string> labels(t.size());
  if (t.empty()) return labels;
  auto add = [&](std::size_t i, const std::string& label) {
    if (!labels[i].empty()) labels[i] += "%3B%20";  // "; " between labels on one sample
    labels[i] += encodeLabel(label);
  };
  for (const auto& a : annotations) {
    if (a.end_s > a.start_s) {  // range: every sample inside
      for (auto i = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a.start_s) - t.begin());
           i < t.size() && t[i] <= a.end_s; ++i) {
        add(i, a.label);
      }
      continue;
    }
    // Instant marker: the nearest sample (the earlier one on a tie).
    auto hi = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a.start_s) - t.begin());
    std::size_t best = hi;
    if (hi == t.size()) best = t.size() - 1;
    else if (hi > 0 && a.start_s - t[hi - 1] <= t[hi] - a.start_s) best = hi - 1;
    add(best, a.label);
  }
  return labels;
}

const std::vector<std::string>& exportColumnNames() { return kNames; }

std::string decodeEventLabel(const std::string& field) {
  std::string out;
  for (std::size_t i = 0; i < field.size(); ++i) {
    unsigned v = 0;
    if (field[i] == '%' && i + 2 < field.size() &&
        std::from_chars(field.data() + i + 1, field.data() + i + 3, v, 16).ptr == field.data() + i + 3) {
      out += static_cast<char>(v);
      i += 2;
    } else {
      out += field[i];
    }
  }
  return out;
}

std::vector<std::string> defaultExportColumns(bool has_host_time, bool aided) {
  // event right after the times: the generic CSV reader drops an empty last field.
  std::vector<std::string> cols;
  for (int i : {kHostTime, kTime, kDt, kGap, kEvent}) {
    if (i != kHostTime || has_host_time) cols.push_back(kNames[static_cast<std::size_t>(i)]);
  }
  for (int i = kLat; i < kEvent; ++i) {
    if (i >= kSigN && i <= kCorrNe && !aided) continue;
    cols.push_back(kNames[static_cast<std::size_t>(i)]);
  }
  return cols;
}

ExportCsvWriter::ExportCsvWriter(const std::string& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  for (const auto& c : columns_) {
    const auto it = std::find(kNames.begin(), kNames.end(), c);
    if (it == kNames.end()) {
      error_ = "unknown column '" + c + "'";
      return;
    }
    ids_.push_back(static_cast<int>(it - kNames.begin()));
  }
  if (ids_.empty()) {
    error_ = "no columns to write";
    return;
  }
  if (path.empty()) return;  // validation only
  if (!out_.open(path)) error_ = out_.error();
  file_ = out_.get();
}

ExportCsvWriter::~ExportCsvWriter() = default;

void ExportCsvWriter::writeHeader(const std::vector<std::string>& comments) {
  if (!ok()) return;
  std::string text;
  for (const auto& c : comments) text += "# " + oneLine(c) + "\n";
  for (std::size_t i = 0; i < columns_.size(); ++i) text += (i ? "," : "") + columns_[i];
  text += '\n';
  if (std::fputs(text.c_str(), file_) < 0) failed_ = true;
}

void ExportCsvWriter::write(const ExportRow& row) {
  if (!ok()) return;
  const ImuSample& s = *row.sample;
  const PipelineOutput& o = *row.output;
  if (!finiteSolution(o.nav, error_)) {
    failed_ = true;
    return;
  }
  const OutputAttitudeDeg att = outputAttitudeDeg(tracker_.update(o.nav.C_n_b));  // as NavCsvWriter
  const bool rates = s.has(sample_flags::kHasRates);
  const Eigen::Vector3d gyro = rates ? s.gyro_rad_s : Eigen::Vector3d(s.dtheta_rad / s.dt_s);
  const Eigen::Vector3d accel = rates ? s.accel_m_s2 : Eigen::Vector3d(s.dvel_m_s / s.dt_s);
  line_.clear();
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (i) line_ += ',';
    switch (ids_[i]) {
      case kHostTime: appendNumber(line_, row.host_time_s); break;
      case kTime: appendNumber(line_, s.time_s); break;
      case kDt: appendNumber(line_, s.dt_s); break;
      case kGap: appendNumber(line_, o.gap_before_s); break;
      case kLat: appendNumber(line_, units::radToDeg(o.nav.lat_rad)); break;
      case kLon: appendNumber(line_, units::radToDeg(o.nav.lon_rad)); break;
      case kHeight: appendNumber(line_, o.nav.height_m); break;
      case kVelN: appendNumber(line_, o.nav.vel_n_m_s.x()); break;
      case kVelE: appendNumber(line_, o.nav.vel_n_m_s.y()); break;
      case kVelD: appendNumber(line_, o.nav.vel_n_m_s.z()); break;
      case kRoll: appendNumber(line_, att.roll); break;
      case kPitch: appendNumber(line_, att.pitch); break;
      case kYaw: appendNumber(line_, att.yaw); break;
      case kSigN: appendNumber(line_, o.sigma_pos_ned_m.x()); break;
      case kSigE: appendNumber(line_, o.sigma_pos_ned_m.y()); break;
      case kSigD: appendNumber(line_, o.sigma_pos_ned_m.z()); break;
      case kSigYaw: appendNumber(line_, units::radToDeg(o.sigma_yaw_rad)); break;
      case kCorrNe: appendNumber(line_, o.corr_ne); break;
      case kStationary: line_ += o.stationary ? '1' : '0'; break;
      case kZupt: line_ += o.zupt ? '1' : '0'; break;
      case kStatistic: appendNumber(line_, o.detection.statistic); break;
      case kThreshold: appendNumber(line_, o.detection.threshold); break;
      case kGyroX: appendNumber(line_, gyro.x()); break;
      case kGyroY: appendNumber(line_, gyro.y()); break;
      case kGyroZ: appendNumber(line_, gyro.z()); break;
      case kAccelX: appendNumber(line_, accel.x()); break;
      case kAccelY: appendNumber(line_, accel.y()); break;
      case kAccelZ: appendNumber(line_, accel.z()); break;
      case kTemperature: appendNumber(line_, s.temperature_c); break;
      case kEvent: if (row.event) line_ += *row.event; break;
      default: break;
    }
  }
  line_ += '\n';
  if (std::fputs(line_.c_str(), file_) < 0) failed_ = true;
}

bool ExportCsvWriter::close() { return closeOutput(out_, file_, failed_, error_); }

}  // namespace sd
