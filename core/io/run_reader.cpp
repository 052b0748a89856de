#include "core/io/run_reader.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string_view>

namespace sd {

namespace {

bool parseField(std::string_view f, double& v) {
  if (f == "nan") {
    v = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

template <typename Int>
bool parseInt(std::string_view f, Int& v) {
  const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

// The line of run.json holding "state", for the interrupted-run warning (1 when not found).
std::size_t stateLine(const std::string& meta_path) {
  std::ifstream in(meta_path, std::ios::binary);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find("\"state\"") != std::string::npos) return n;
  }
  return 1;
}

}  // namespace

RunReader::RunReader(const std::string& run_dir, ErrorPolicy policy) {
  policy_ = policy;
  source_name_ = run_dir + "/" + run_files::kSamples;
  info_ = inspectRun(run_dir);
  if (!info_.valid) {
    failOpen(info_.error);
    return;
  }
  if (info_.interrupted) {
    // Said by every command that reads a run (convert, export, process), so nobody takes a cut-off run
    // for a whole one.
    const std::string meta = run_dir + "/" + run_files::kMetadata;
    warn({meta, stateLine(meta), 0,
          "interrupted recording: state is still \"recording\" (the recorder never closed it: a crash, kill or "
          "power loss); read up to where it stops. Recover it by opening it in strapdown-studio"});
  }
  lines_ = std::make_unique<LineReader>(source_name_);
  if (!lines_->isOpen()) {
    failOpen("cannot open");
    return;
  }
  std::string_view line;
  while (lines_->next(line)) {
    if (!line.empty() && line.front() == '#') continue;
    if (line != kRunSamplesHeader) {
      failOpen("unexpected column header (not a format-" + std::to_string(kRunFormatVersion) + " run)");
      return;
    }
    open_ = true;
    return;
  }
  failOpen("no column header");
}

bool RunReader::read(ImuSample& out) {
  if (!open_ || stopped_on_error_) return false;
  std::string_view line;
  while (lines_->next(line)) {
    if (line.empty()) continue;
    if (lines_->lastLineUnterminated()) {
      // The writer appends whole rows, so a row without its newline was cut by a crash or kill.
      problems_.add({source_name_, lines_->lineNumber(), lines_->lineOffset(),
                     "last row cut off (interrupted recording); dropped"});
      return false;
    }
    std::string_view f[kRunSampleColumns + 1];
    std::size_t n = 0, i = 0;
    while (n <= kRunSampleColumns) {
      const auto comma = line.find(',', i);
      f[n++] = line.substr(i, comma == std::string_view::npos ? std::string_view::npos : comma - i);
      if (comma == std::string_view::npos) break;
      i = comma + 1;
    }
    if (n != kRunSampleColumns) {
      if (!report({source_name_, lines_->lineNumber(), lines_->lineOffset(),
                   "expected " + std::to_string(kRunSampleColumns) + " fields, found " + std::to_string(n)})) {
        return false;
      }
      continue;
    }
    ImuSample s;
    double host = 0.0;
    bool good = parseField(f[0], host) && parseField(f[1], s.time_s) && parseField(f[2], s.dt_s);
    for (int k = 0; k < 3 && good; ++k) {
      good = parseField(f[3 + k], s.dtheta_rad[k]) && parseField(f[6 + k], s.dvel_m_s[k]) &&
             parseField(f[9 + k], s.gyro_rad_s[k]) && parseField(f[12 + k], s.accel_m_s2[k]);
    }
    good = good && parseField(f[15], s.temperature_c);
    for (std::size_t k = 0; k < 8 && good; ++k) good = parseInt(f[16 + k], s.raw[k]);
    good = good && parseInt(f[24], s.flags);
    if (!good) {
      if (!report({source_name_, lines_->lineNumber(), lines_->lineOffset(), "a field is not a number"})) return false;
      continue;
    }
    last_host_time_s_ = host;
    out = s;
    return true;
  }
  return false;
}

std::unique_ptr<SampleReader> openRunReader(const std::string& run_dir, std::string& error, ErrorPolicy policy) {
  auto reader = std::make_unique<RunReader>(run_dir, policy);
  if (!reader->isOpen()) {
    error = reader->problems().kept().empty() ? run_dir + ": cannot open run" : reader->problems().kept()[0].message();
    return nullptr;
  }
  return reader;
}

}  // namespace sd
