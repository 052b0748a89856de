#include "core/io/run_journal.hpp"

#include "core/pipeline/motion_profile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/io/export_json.hpp"
#include "core/io/run_format.hpp"
#include "core/nav/units.hpp"

namespace sd {

namespace {

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

// The journal's numbers: JSON null (a non-finite value) reads as NaN.
double numberAt(const JsonValue& o, const char* key, double fallback) {
  const JsonValue* v = o.find(key);
  if (!v) return fallback;
  return v->type == JsonValue::Type::Number ? v->number : std::nan("");
}

bool vector3At(const JsonValue& o, const char* key, Eigen::Vector3d& out) {
  const JsonValue* v = o.find(key);
  if (!v || v->type != JsonValue::Type::Array || v->items.size() != 3) return false;
  for (int k = 0; k < 3; ++k) {
    const JsonValue& item = v->items[static_cast<std::size_t>(k)];
    if (item.type != JsonValue::Type::Number) return false;
    out[k] = item.number;
  }
  return true;
}

bool boolAt(const JsonValue& o, const char* key, bool fallback) {
  const JsonValue* v = o.find(key);
  return v && v->type == JsonValue::Type::Bool ? v->boolean : fallback;
}

// Folds one parsed line into `j`; an empty string when it was understood, else the reason.
std::string foldEntry(const JsonValue& e, SessionJournal& j) {
  const std::string kind = e.stringOr("kind", "");
  if (kind.empty()) return "no \"kind\"";
  if (kind == "initial") {
    JournalInitial i;
    i.lat_deg = numberAt(e, "lat_deg", std::nan(""));
    i.lon_deg = numberAt(e, "lon_deg", std::nan(""));
    i.height_m = numberAt(e, "height_m", 0.0);
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    vector3At(e, "vel_n_m_s", v);
    i.vel_n_m_s = {v.x(), v.y(), v.z()};
    i.roll_deg = numberAt(e, "roll_deg", 0.0);
    i.pitch_deg = numberAt(e, "pitch_deg", 0.0);
    i.yaw_deg = numberAt(e, "yaw_deg", 0.0);
    i.level_from_rest = boolAt(e, "level_from_rest", false);
    if (!std::isfinite(i.lat_deg) || !std::isfinite(i.lon_deg) || std::abs(i.lat_deg) > 90.0)
      return "initial: needs a latitude within [-90, 90] deg and a longitude";
    j.initial = i;
  } else if (kind == "aiding") {
    const auto mode = aidingModeFromName(e.stringOr("mode", ""));
    if (!mode) return "aiding: mode must be none, zupt or zupt+nhc";
    JournalAiding a;
    a.mode = *mode;
    a.residual_window = static_cast<int>(numberAt(e, "residual_window", a.residual_window));
    a.false_alarm = numberAt(e, "false_alarm", a.false_alarm);
    if (a.residual_window < 3 || !(a.false_alarm > 0.0 && a.false_alarm < 1.0))
      return "aiding: residual_window must be >= 3 and false_alarm within (0, 1)";
    j.aiding = a;
  } else if (kind == "detector") {
    const auto k = detectorKindFromString(e.stringOr("detector", ""));
    if (!k) return "detector: unknown detector kind";
    JournalDetector d;
    d.kind = *k;
    d.window = static_cast<int>(numberAt(e, "window", d.window));
    d.multiplier = numberAt(e, "multiplier", d.multiplier);
    d.thresholds_from_rest = boolAt(e, "thresholds_from_rest", true);
    d.profile = e.stringOr("profile", "cart");
    if (!motionProfileFromString(d.profile)) return "detector: profile must be cart or foot, got '" + d.profile + "'";
    vector3At(e, "gyro_var_rad2_s2", d.gyro_var_rad2_s2);
    vector3At(e, "accel_var_m2_s4", d.accel_var_m2_s4);
    if (d.window < 2 || !(d.multiplier > 0.0)) return "detector: window must be >= 2 and multiplier positive";
    if (!d.thresholds_from_rest && !((d.gyro_var_rad2_s2.array() > 0.0).all() && (d.accel_var_m2_s4.array() > 0.0).all()))
      return "detector: fixed thresholds must be positive";
    j.detector = d;
  } else if (kind == "calibration_applied") {
    Eigen::Vector3d g, a;
    if (!vector3At(e, "gyro_bias_rad_s", g) || !vector3At(e, "accel_bias_m_s2", a))
      return "calibration_applied: needs gyro_bias_rad_s and accel_bias_m_s2 (3 numbers each)";
    j.calibration_applied = std::pair{g, a};
  } else if (kind == "calibration_captured") {
    JournalCapture c;
    c.t0_s = numberAt(e, "t0_s", std::nan(""));
    c.t1_s = numberAt(e, "t1_s", std::nan(""));
    c.samples = static_cast<std::uint64_t>(std::max(0.0, numberAt(e, "samples", 0.0)));
    if (!vector3At(e, "gyro_bias_rad_s", c.gyro_bias_rad_s) || !vector3At(e, "accel_bias_m_s2", c.accel_bias_m_s2))
      return "calibration_captured: needs gyro_bias_rad_s and accel_bias_m_s2 (3 numbers each)";
    j.captures.push_back(c);
  } else if (kind == "axes") {
    const std::string spec = e.stringOr("spec", "");
    if (spec.empty()) return "axes: needs \"spec\"";
    j.axes = spec;
  } else if (kind == "mount") {
    const std::array<double, 3> rpy{numberAt(e, "roll_deg", std::nan("")), numberAt(e, "pitch_deg", std::nan("")),
                                    numberAt(e, "yaw_deg", std::nan(""))};
    for (double v : rpy)
      if (!std::isfinite(v)) return "mount: needs roll_deg, pitch_deg, yaw_deg";
    j.mount_rpy_deg = rpy;
    j.estimate_mount = boolAt(e, "estimate", false);
  } else if (kind == "annotation_add" || kind == "annotation_edit") {
    JournalAnnotation a;
    a.id = static_cast<std::uint64_t>(numberAt(e, "id", 0.0));
    a.start_s = numberAt(e, "start_s", std::nan(""));
    a.end_s = numberAt(e, "end_s", a.start_s);
    a.label = e.stringOr("label", "");
    a.category = e.stringOr("category", "");
    if (a.id == 0 || !std::isfinite(a.start_s) || !std::isfinite(a.end_s) || a.end_s < a.start_s)
      return kind + ": needs an id > 0 and finite start_s <= end_s";
    auto it = std::find_if(j.annotations.begin(), j.annotations.end(), [&](const auto& x) { return x.id == a.id; });
    if (kind == "annotation_add") {
      if (it != j.annotations.end()) return "annotation_add: id " + std::to_string(a.id) + " already exists";
      j.annotations.push_back(a);
    } else {
      if (it == j.annotations.end()) return "annotation_edit: no annotation with id " + std::to_string(a.id);
      *it = a;
    }
  } else if (kind == "annotation_delete") {
    const auto id = static_cast<std::uint64_t>(numberAt(e, "id", 0.0));
    auto it = std::find_if(j.annotations.begin(), j.annotations.end(), [&](const auto& x) { return x.id == id; });
    if (it == j.annotations.end()) return "annotation_delete: no annotation with id " + std::to_string(id);
    j.annotations.erase(it);
  } else if (kind == "session") {
    // Informational (who connected to what); nothing to fold.
  } else {
    return "unknown kind \"" + kind + "\" (written by a newer version?)";
  }
  return {};
}

std::uint64_t lastSeq(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t seq = 0;
  for (std::string line; std::getline(in, line);) {
    JsonValue v;
    std::string why;
    if (parseJson(line, v, why)) seq = std::max(seq, static_cast<std::uint64_t>(std::max(0.0, v.numberOr("seq", 0.0))));
  }
  return seq;
}

}  // namespace

JournalEntry& JournalEntry::number(const std::string& key, double v) {
  fields_ += ", " + jsonQuote(key) + ": " + sd::number(v);
  return *this;
}
JournalEntry& JournalEntry::integer(const std::string& key, std::int64_t v) {
  fields_ += ", " + jsonQuote(key) + ": " + std::to_string(v);
  return *this;
}
JournalEntry& JournalEntry::text(const std::string& key, const std::string& v) {
  fields_ += ", " + jsonQuote(key) + ": " + jsonQuote(v);
  return *this;
}
JournalEntry& JournalEntry::flag(const std::string& key, bool v) {
  fields_ += ", " + jsonQuote(key) + (v ? ": true" : ": false");
  return *this;
}
JournalEntry& JournalEntry::vector3(const std::string& key, const Eigen::Vector3d& v) {
  fields_ += ", " + jsonQuote(key) + ": [" + sd::number(v.x()) + ", " + sd::number(v.y()) + ", " + sd::number(v.z()) + "]";
  return *this;
}

RunJournal::RunJournal(const std::string& dir) : path_(dir + "/" + run_files::kJournal) {
  seq_ = lastSeq(path_);
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) error_ = path_ + ": cannot open for appending: " + std::strerror(errno);
}

RunJournal::~RunJournal() {
  if (fd_ >= 0) ::close(fd_);
}

bool RunJournal::append(const JournalEntry& e, double device_time_s) {
  if (fd_ < 0) return false;
  const std::string line = "{\"seq\": " + std::to_string(seq_ + 1) + ", \"utc\": " + jsonQuote(utcNowIso8601()) +
                           ", \"device_time_s\": " + sd::number(device_time_s) + ", \"kind\": " + jsonQuote(e.kind()) +
                           e.fields() + "}\n";
  // One write of the whole line: O_APPEND puts it at the end in one piece, so a crash leaves either
  // the line or a cut-off last line, never two interleaved.
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = path_ + ": write failed: " + std::strerror(errno);
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  // Operator actions are rare (a few a minute): syncing each costs nothing that matters and makes
  // the entry survive a power cut too, not only kill -9.
  if (::fdatasync(fd_) != 0) {
    error_ = path_ + ": sync failed: " + std::strerror(errno);
    return false;
  }
  ++seq_;
  error_.clear();
  return true;
}

bool readRunJournal(const std::string& dir, SessionJournal& out, std::string& error) {
  out = SessionJournal{};
  const std::string path = dir + "/" + run_files::kJournal;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (errno == ENOENT) return true;
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  out.present = true;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    ++line_no;
    const auto nl = text.find('\n', pos);
    const std::string where = std::string(run_files::kJournal) + ":" + std::to_string(line_no) + ": ";
    if (nl == std::string::npos) {
      out.problems.push_back(where + "cut off (no end of line: the session ended while writing it); skipped");
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    JsonValue v;
    std::string why;
    if (!parseJson(line, v, why) || v.type != JsonValue::Type::Object) {
      out.problems.push_back(where + (why.empty() ? "not a JSON object" : why) + "; skipped");
      continue;
    }
    if (const std::string reason = foldEntry(v, out); !reason.empty()) {
      out.problems.push_back(where + reason + "; skipped");
      continue;
    }
    ++out.entries;
  }
  return true;
}

void applyJournal(const SessionJournal& j, PipelineOptions& o) {
  if (j.initial) {
    const JournalInitial& i = *j.initial;
    o.initial.lat_rad = units::degToRad(i.lat_deg);
    o.initial.lon_rad = units::degToRad(i.lon_deg);
    o.initial.height_m = i.height_m;
    o.initial.vel_n_m_s = {i.vel_n_m_s[0], i.vel_n_m_s[1], i.vel_n_m_s[2]};
    o.initial.setAttitude({units::degToRad(i.roll_deg), units::degToRad(i.pitch_deg), units::degToRad(i.yaw_deg)});
    o.level_from_rest = i.level_from_rest;
    if (i.level_from_rest) o.user_yaw = true;
  }
  if (j.mount_rpy_deg) {
    const auto& m = *j.mount_rpy_deg;
    o.mount = {units::degToRad(m[0]), units::degToRad(m[1]), units::degToRad(m[2])};
    o.aiding_options.estimate_mount = j.estimate_mount;
  }
  if (j.calibration_applied) {
    o.gyro_bias_rad_s = j.calibration_applied->first;
    o.accel_bias_m_s2 = j.calibration_applied->second;
  }
  if (j.aiding) {
    o.aiding = j.aiding->mode;
    o.residual.window = j.aiding->residual_window;
    o.residual.false_alarm = j.aiding->false_alarm;
  }
  if (j.detector && j.detector->profile == "foot") {
    applyMotionProfile(MotionProfile::Foot, o);  // as the window's panel: the profile sets the detector
    if (j.aiding) o.detector.false_alarm = j.aiding->false_alarm;  // and its false-alarm field is the GLRT's
  } else if (j.detector) {
    const JournalDetector& d = *j.detector;
    o.detector.kind = d.kind;
    o.detector.window = d.window;
    o.detector.multiplier = d.multiplier;
    // As the window's settings panel builds them: fixed per-axis thresholds are the variance detector's.
    if (d.kind == DetectorKind::Variance && !d.thresholds_from_rest) {
      o.detector_from_rest = false;
      o.detector.gyro_ref_var_rad2_s2 = d.gyro_var_rad2_s2;
      o.detector.accel_ref_var_m2_s4 = d.accel_var_m2_s4;
      o.detector.multiplier = 1.0;
    } else {
      o.detector_from_rest = true;
    }
  }
}

namespace {
JsonValue jsonNumberValue(double v) {
  JsonValue j;
  if (std::isfinite(v)) {
    j.type = JsonValue::Type::Number;
    j.number = v;
  }
  return j;
}
JsonValue jsonTextValue(const std::string& t) {
  JsonValue j;
  j.type = JsonValue::Type::String;
  j.text = t;
  return j;
}
JsonValue jsonBoolValue(bool b) {
  JsonValue j;
  j.type = JsonValue::Type::Bool;
  j.boolean = b;
  return j;
}
JsonValue jsonVector(const Eigen::Vector3d& v) {
  JsonValue j;
  j.type = JsonValue::Type::Array;
  for (int k = 0; k < 3; ++k) j.items.push_back(jsonNumberValue(v[k]));
  return j;
}
JsonValue jsonObject(std::vector<JsonMember> members) {
  JsonValue j;
  j.type = JsonValue::Type::Object;
  j.members = std::move(members);
  return j;
}
void setMember(JsonValue& root, const std::string& key, JsonValue v) {
  for (auto& [k, value] : root.members) {
    if (k == key) {
      value = std::move(v);
      return;
    }
  }
  root.members.push_back({key, std::move(v)});
}
}  // namespace

bool readRunSession(const std::string& dir, RunJsonContent& meta, SessionJournal& journal, std::string& error) {
  if (!readRunJson(dir + "/" + run_files::kMetadata, meta, error)) return false;
  if (!readRunJournal(dir, journal, error)) return false;
  if (!journal.present) return true;
  JsonValue& root = meta.root;
  if (journal.initial) {
    const JournalInitial& i = *journal.initial;
    meta.has_initial = true;
    meta.lat_deg = i.lat_deg;
    meta.lon_deg = i.lon_deg;
    meta.height_m = i.height_m;
    for (int k = 0; k < 3; ++k) meta.vel_n_m_s[k] = i.vel_n_m_s[static_cast<std::size_t>(k)];
    meta.roll_deg = i.roll_deg;
    meta.pitch_deg = i.pitch_deg;
    meta.yaw_deg = i.yaw_deg;
    setMember(root, "initial",
              jsonObject({{"lat_deg", jsonNumberValue(i.lat_deg)},
                          {"lon_deg", jsonNumberValue(i.lon_deg)},
                          {"height_m", jsonNumberValue(i.height_m)},
                          {"vel_n_m_s", jsonVector({i.vel_n_m_s[0], i.vel_n_m_s[1], i.vel_n_m_s[2]})},
                          {"roll_deg", jsonNumberValue(i.roll_deg)},
                          {"pitch_deg", jsonNumberValue(i.pitch_deg)},
                          {"yaw_deg", jsonNumberValue(i.yaw_deg)},
                          {"level_from_rest", jsonBoolValue(i.level_from_rest)},
                          {"source", jsonTextValue("journal")}}));
  }
  if (journal.calibration_applied || !journal.captures.empty()) {
    std::vector<JsonMember> cal;
    if (journal.calibration_applied) {
      cal.push_back({"applied_gyro_bias_rad_s", jsonVector(journal.calibration_applied->first)});
      cal.push_back({"applied_accel_bias_m_s2", jsonVector(journal.calibration_applied->second)});
    }
    JsonValue captures;
    captures.type = JsonValue::Type::Array;
    for (const JournalCapture& c : journal.captures) {
      captures.items.push_back(jsonObject({{"t0_s", jsonNumberValue(c.t0_s)},
                                           {"t1_s", jsonNumberValue(c.t1_s)},
                                           {"samples", jsonNumberValue(static_cast<double>(c.samples))},
                                           {"gyro_bias_rad_s", jsonVector(c.gyro_bias_rad_s)},
                                           {"accel_bias_m_s2", jsonVector(c.accel_bias_m_s2)}}));
    }
    cal.push_back({"captures", std::move(captures)});
    setMember(root, "calibration", jsonObject(std::move(cal)));
  }
  if (journal.detector) {
    const JournalDetector& d = *journal.detector;
    std::vector<JsonMember> t = {
        {"profile", jsonTextValue(d.profile)},
        {"detector", jsonTextValue(std::string(toString(d.kind)))},
        {"window_samples", jsonNumberValue(d.window)},
        {"multiplier", jsonNumberValue(d.multiplier)},
        {"thresholds_from_rest", jsonBoolValue(d.thresholds_from_rest)}};
    if (!d.thresholds_from_rest) {
      t.push_back({"gyro_var_rad2_s2", jsonVector(d.gyro_var_rad2_s2)});
      t.push_back({"accel_var_m2_s4", jsonVector(d.accel_var_m2_s4)});
    }
    setMember(root, "thresholds", jsonObject(std::move(t)));
  }
  if (journal.aiding) {
    setMember(root, "aiding",
              jsonObject({{"mode", jsonTextValue(aidingModeName(journal.aiding->mode))},
                          {"residual_window_samples", jsonNumberValue(journal.aiding->residual_window)},
                          {"false_alarm", jsonNumberValue(journal.aiding->false_alarm)}}));
  }
  if (journal.axes) setMember(root, "axes", jsonTextValue(*journal.axes));
  if (journal.mount_rpy_deg) {
    const auto& m = *journal.mount_rpy_deg;
    setMember(root, "mount", jsonObject({{"roll_deg", jsonNumberValue(m[0])}, {"pitch_deg", jsonNumberValue(m[1])},
                                         {"yaw_deg", jsonNumberValue(m[2])},
                                         {"estimated", jsonBoolValue(journal.estimate_mount)}}));
  }
  JsonValue notes;
  notes.type = JsonValue::Type::Array;
  if (const JsonValue* a = root.find("annotations"); a && a->type == JsonValue::Type::Array) notes = *a;
  for (const JournalAnnotation& a : journal.annotations) {
    meta.annotations.push_back({a.start_s, a.end_s, a.label});
    notes.items.push_back(jsonObject({{"start_s", jsonNumberValue(a.start_s)},
                                      {"end_s", jsonNumberValue(a.end_s)},
                                      {"label", jsonTextValue(a.label)},
                                      {"category", jsonTextValue(a.category)}}));
  }
  setMember(root, "annotations", std::move(notes));
  JsonValue problems;
  problems.type = JsonValue::Type::Array;
  for (const auto& p : journal.problems) problems.items.push_back(jsonTextValue(p));
  setMember(root, "journal", jsonObject({{"file", jsonTextValue(run_files::kJournal)},
                                         {"entries", jsonNumberValue(static_cast<double>(journal.entries))},
                                         {"skipped_lines", std::move(problems)}}));
  return true;
}

std::string aidingModeName(AidingMode m) {
  switch (m) {
    case AidingMode::None: return "none";
    case AidingMode::Zupt: return "zupt";
    case AidingMode::ZuptNhc: return "zupt+nhc";
  }
  return "none";
}

std::optional<AidingMode> aidingModeFromName(const std::string& name) {
  if (name == "none") return AidingMode::None;
  if (name == "zupt") return AidingMode::Zupt;
  if (name == "zupt+nhc") return AidingMode::ZuptNhc;
  return std::nullopt;
}

}  // namespace sd
