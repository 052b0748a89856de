#include "core/io/run_format.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/export_json.hpp"

namespace sd {

namespace {

// Shortest round-trip decimal; JSON has no NaN, so non-finite values become null.
std::string jsonNumber(double v) {
  if (!(v - v == 0.0)) return "null";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string jsonUint(std::uint64_t v) { return std::to_string(v); }

// Reads `"key": "value"` or `"key": number` from our own flat-keyed run.json. The keys looked up
// here are unique in the layout runMetadataToJson writes, so a full JSON parser is not needed.
bool findJsonValue(const std::string& text, const std::string& key, std::string& value) {
  const std::string needle = "\"" + key + "\"";
  const auto k = text.find(needle);
  if (k == std::string::npos) return false;
  auto i = text.find(':', k + needle.size());
  if (i == std::string::npos) return false;
  ++i;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\t' || text[i] == '\r')) ++i;
  if (i >= text.size()) return false;
  if (text[i] == '"') {
    const auto e = text.find('"', i + 1);
    if (e == std::string::npos) return false;
    value = text.substr(i + 1, e - i - 1);
    return true;
  }
  auto e = i;
  while (e < text.size() && text[e] != ',' && text[e] != '\n' && text[e] != '}') ++e;
  value = text.substr(i, e - i);
  return true;
}

bool fsyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

// Cuts everything after the last '\n' (a row the writer was killed in the middle of).
bool truncatePartialLine(const std::string& path, std::uint64_t& complete_lines, std::string& error) {
  complete_lines = 0;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return true;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open";
    return false;
  }
  std::uint64_t last_newline_end = 0, pos = 0;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < n; ++i) {
      if (buf[i] == '\n') {
        ++complete_lines;
        last_newline_end = pos + i + 1;
      }
    }
    pos += n;
  }
  if (pos != last_newline_end) {
    std::filesystem::resize_file(path, last_newline_end, ec);
    if (ec) {
      error = path + ": cannot truncate: " + ec.message();
      return false;
    }
  }
  return true;
}

}  // namespace

std::string utcNowIso8601() {
  const auto now = std::chrono::system_clock::now();
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count();
  const std::time_t t = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms % 1000));
  return buf;
}

std::string runMetadataToJson(const RunMetadata& m) {
  std::ostringstream o;
  o << "{\n";
  o << "  \"format\": \"strapdown-run\",\n";
  o << "  \"format_version\": " << kRunFormatVersion << ",\n";
  o << "  \"state\": " << jsonQuote(m.state) << ",\n";
  o << "  \"software_version\": " << jsonQuote(m.software_version) << ",\n";
  o << "  \"created_utc\": " << jsonQuote(m.created_utc) << ",\n";
  o << "  \"closed_utc\": " << jsonQuote(m.closed_utc) << ",\n";
  o << "  \"source\": " << jsonQuote(m.source) << ",\n";
  o << "  \"files\": {\"samples\": \"samples.csv\", \"raw\": \"raw.bin\", \"raw_chunks\": \"raw_chunks.csv\", "
       "\"events\": \"events.csv\"},\n";
  o << "  \"device\": {\"port\": " << jsonQuote(m.device_port)
    << ", \"serial_number\": " << jsonQuote(m.device_serial_number)
    << ", \"vid_pid\": " << jsonQuote(m.device_vid_pid) << ", \"protocol\": " << jsonQuote(m.protocol)
    << ", \"baud\": " << m.baud << "},\n";
  o << "  \"decoder\": {\"rate_range_deg_s\": " << jsonNumber(m.rate_range_deg_s)
    << ", \"accel_range_g\": " << jsonNumber(m.accel_range_g)
    << ", \"negate_accel\": " << (m.negate_accel ? "true" : "false")
    << ", \"nominal_rate_hz\": " << jsonNumber(m.nominal_rate_hz) << "},\n";
  o << "  \"initial\": {\"lat_deg\": " << jsonNumber(m.init_lat_deg) << ", \"lon_deg\": " << jsonNumber(m.init_lon_deg)
    << ", \"height_m\": " << jsonNumber(m.init_height_m) << ", \"vel_n_m_s\": [" << jsonNumber(m.init_vel_n_m_s[0])
    << ", " << jsonNumber(m.init_vel_n_m_s[1]) << ", " << jsonNumber(m.init_vel_n_m_s[2])
    << "], \"roll_deg\": " << jsonNumber(m.init_roll_deg) << ", \"pitch_deg\": " << jsonNumber(m.init_pitch_deg)
    << ", \"yaw_deg\": " << jsonNumber(m.init_yaw_deg) << "},\n";
  for (const auto& [name, value] : m.sections) o << "  " << jsonQuote(name) << ": " << value << ",\n";
  o << "  \"annotations\": [";
  for (std::size_t i = 0; i < m.annotations.size(); ++i) {
    o << (i ? ",\n    " : "\n    ") << "{\"time_s\": " << jsonNumber(m.annotations[i].time_s)
      << ", \"text\": " << jsonQuote(m.annotations[i].text) << "}";
  }
  o << (m.annotations.empty() ? "],\n" : "\n  ],\n");
  const RunCounters& c = m.counters;
  o << "  \"counters\": {\"samples\": " << jsonUint(c.samples) << ", \"raw_bytes\": " << jsonUint(c.raw_bytes)
    << ", \"gaps\": " << jsonUint(c.gaps) << ", \"lost_packets\": " << jsonUint(c.lost_packets)
    << ", \"checksum_failures\": " << jsonUint(c.checksum_failures) << ", \"resyncs\": " << jsonUint(c.resyncs)
    << ", \"timestamp_anomalies\": " << jsonUint(c.timestamp_anomalies)
    << ", \"link_losses\": " << jsonUint(c.link_losses) << "}\n";
  o << "}\n";
  return o.str();
}

bool writeRunMetadata(const std::string& dir, const RunMetadata& m, std::string& error) {
  const std::string final_path = dir + "/" + run_files::kMetadata;
  const std::string tmp_path = final_path + ".tmp";
  const std::string text = runMetadataToJson(m);
  std::FILE* f = std::fopen(tmp_path.c_str(), "w");
  if (!f) {
    error = tmp_path + ": cannot open for writing: " + std::strerror(errno);
    return false;
  }
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                     ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    error = tmp_path + ": write failed: " + std::strerror(errno);
    return false;
  }
  // rename() is atomic on POSIX: a reader sees the old or the new file, never a mix.
  if (std::rename(tmp_path.c_str(), final_path.c_str()) != 0) {
    error = final_path + ": rename failed: " + std::strerror(errno);
    return false;
  }
  fsyncPath(dir);  // make the rename itself durable; best effort
  return true;
}

bool isRunFolder(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec) &&
         std::filesystem::exists(std::filesystem::path(path) / run_files::kMetadata, ec);
}

RunInfo inspectRun(const std::string& dir) {
  RunInfo info;
  const std::string meta_path = dir + "/" + run_files::kMetadata;
  std::ifstream in(meta_path, std::ios::binary);
  if (!in) {
    info.error = meta_path + ": cannot open (not a run folder?)";
    return info;
  }
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  std::string format;
  if (!findJsonValue(text, "format", format) || format != "strapdown-run") {
    info.error = meta_path + ": not a strapdown run (no \"format\": \"strapdown-run\")";
    return info;
  }
  std::error_code ec;
  if (!std::filesystem::exists(dir + "/" + run_files::kSamples, ec)) {
    info.error = dir + "/" + run_files::kSamples + ": missing";
    return info;
  }
  findJsonValue(text, "state", info.state);
  findJsonValue(text, "software_version", info.software_version);
  std::string samples;
  if (findJsonValue(text, "samples", samples)) {
    // The "files" object also has a "samples" key (a string); the counters one is numeric.
    const auto c = text.find("\"counters\"");
    if (c != std::string::npos && findJsonValue(text.substr(c), "samples", samples)) {
      info.samples_in_metadata = std::strtoull(samples.c_str(), nullptr, 10);
    }
  }
  info.interrupted = info.state == "recording";
  info.valid = true;
  return info;
}

std::vector<std::string> findInterruptedRuns(const std::string& parent) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(parent, ec)) {
    const std::string path = entry.path().string();
    if (entry.is_directory(ec) && isRunFolder(path) && inspectRun(path).interrupted) out.push_back(path);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool recoverRun(const std::string& dir, std::string& error) {
  const RunInfo info = inspectRun(dir);
  if (!info.valid) {
    error = info.error;
    return false;
  }
  std::uint64_t lines = 0, ignored = 0;
  if (!truncatePartialLine(dir + "/" + run_files::kSamples, lines, error)) return false;
  if (!truncatePartialLine(dir + "/" + run_files::kRawChunks, ignored, error)) return false;
  if (!truncatePartialLine(dir + "/" + run_files::kEvents, ignored, error)) return false;
  // Rewrite the metadata keeping what the interrupted writer last saved; only state and totals change.
  // Re-reading every field would need a JSON parser; instead patch the two values in place.
  const std::string meta_path = dir + "/" + run_files::kMetadata;
  std::ifstream in(meta_path, std::ios::binary);
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  in.close();
  const auto replaceValue = [&text](const std::string& key, const std::string& value, std::size_t from) {
    const auto k = text.find("\"" + key + "\"", from);
    if (k == std::string::npos) return;
    auto i = text.find(':', k) + 1;
    while (text[i] == ' ') ++i;
    auto e = i;
    if (text[i] == '"') e = text.find('"', i + 1) + 1;
    else
      while (e < text.size() && text[e] != ',' && text[e] != '}' && text[e] != '\n') ++e;
    text.replace(i, e - i, value);
  };
  // Samples = CSV lines minus the comment lines and the header row the writer puts first.
  std::uint64_t header_lines = 0;
  {
    std::ifstream s(dir + "/" + run_files::kSamples);
    std::string line;
    while (std::getline(s, line) && (line.empty() || line[0] == '#' || line.rfind("host_time_s", 0) == 0)) {
      ++header_lines;
    }
  }
  const std::uint64_t samples = lines > header_lines ? lines - header_lines : 0;
  replaceValue("state", "\"recovered\"", 0);
  replaceValue("closed_utc", "\"" + utcNowIso8601() + "\"", 0);
  const auto c = text.find("\"counters\"");
  if (c != std::string::npos) replaceValue("samples", std::to_string(samples), c);
  const std::string tmp = meta_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out.flush()) {
      error = tmp + ": write failed";
      return false;
    }
  }
  fsyncPath(tmp);
  if (std::rename(tmp.c_str(), meta_path.c_str()) != 0) {
    error = meta_path + ": rename failed: " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace sd
