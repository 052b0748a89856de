#include "core/io/run_writer.hpp"

#include "core/io/run_journal.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>

namespace sd {

namespace {

// Appends the shortest decimal that reads back to exactly `v` (std::to_chars round-trip guarantee),
// so a replayed run feeds the pipeline bit-identical numbers. NaN is written "nan".
char* putDouble(char* p, char* end, double v) {
  if (v != v) {
    std::memcpy(p, "nan", 3);
    return p + 3;
  }
  return std::to_chars(p, end, v).ptr;
}

template <typename Int>
char* putInt(char* p, char* end, Int v) {
  return std::to_chars(p, end, v).ptr;
}

// The window opens the run's journal before the recorder starts (so nothing the operator enters
// at Connect can be lost); a folder holding only that is a new run, not one to protect.
bool holdsOnlyJournal(const std::string& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().filename() != run_files::kJournal) return false;
  }
  return !ec;
}

}  // namespace

RunWriter::RunWriter(const std::string& dir, RunMetadata metadata) : dir_(dir), metadata_(std::move(metadata)) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir_, ec) && !(fs::is_directory(dir_, ec) && holdsOnlyJournal(dir_))) {
    error_ = dir_ + ": already exists and is not an empty folder (a run is never overwritten)";
    return;
  }
  fs::create_directories(dir_, ec);
  if (ec) {
    error_ = dir_ + ": cannot create folder: " + ec.message();
    return;
  }
  if (metadata_.software_version.empty()) metadata_.software_version = STRAPDOWN_VERSION;
  if (metadata_.created_utc.empty()) metadata_.created_utc = utcNowIso8601();
  metadata_.state = "recording";
  samples_ = openFile(run_files::kSamples, nullptr);
  if (samples_) {
    std::fprintf(samples_,
                 "# strapdown run samples, format %d: one row per decoded sample; SI units, body frame FRD "
                 "(x forward, y right, z down); increments cover (time_s - dt_s, time_s]; time_s is device "
                 "time, host_time_s the host clock at arrival; flags: 1 gap, 2 resync, 4 out of order, 8 host "
                 "time, 16 rates valid, 32 raw valid\n%s\n",
                 kRunFormatVersion, kRunSamplesHeader);
  }
  raw_ = openFile(run_files::kRaw, nullptr);
  chunks_ = openFile(run_files::kRawChunks, "host_time_s,offset,length\n");
  events_ = openFile(run_files::kEvents, "host_time_s,device_time_s,kind,detail\n");
  if (!ok()) return;
  if (!writeRunMetadata(dir_, metadata_, error_)) return;
  flush();
}

RunWriter::~RunWriter() { close(); }

std::FILE* RunWriter::openFile(const char* name, const char* header) {
  if (!ok()) return nullptr;
  const std::string path = dir_ + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    fail(path + ": cannot open for writing: " + std::strerror(errno));
    return nullptr;
  }
  std::setvbuf(f, nullptr, _IOFBF, 1 << 16);
  if (header) std::fputs(header, f);
  return f;
}

bool RunWriter::fail(const std::string& what) {
  if (error_.empty()) error_ = what;
  return false;
}

bool RunWriter::writeSample(const ImuSample& s, double host_time_s) {
  if (!ok() || closed_) return false;
  char line[1024];
  char* p = line;
  char* const end = line + sizeof line;
  const auto field = [&](double v) {
    p = putDouble(p, end, v);
    *p++ = ',';
  };
  field(host_time_s);
  field(s.time_s);
  field(s.dt_s);
  for (int i = 0; i < 3; ++i) field(s.dtheta_rad[i]);
  for (int i = 0; i < 3; ++i) field(s.dvel_m_s[i]);
  for (int i = 0; i < 3; ++i) field(s.gyro_rad_s[i]);
  for (int i = 0; i < 3; ++i) field(s.accel_m_s2[i]);
  field(s.temperature_c);
  for (const auto r : s.raw) {
    p = putInt(p, end, r);
    *p++ = ',';
  }
  p = putInt(p, end, s.flags);
  *p++ = '\n';
  const auto n = static_cast<std::size_t>(p - line);
  if (std::fwrite(line, 1, n, samples_) != n) return fail(dir_ + "/samples.csv: write failed: " + std::strerror(errno));
  ++metadata_.counters.samples;
  if (s.has(sample_flags::kGap)) ++metadata_.counters.gaps;
  return true;
}

bool RunWriter::writeRaw(const std::uint8_t* data, std::size_t n, double host_time_s) {
  if (!ok() || closed_) return false;
  if (n == 0) return true;
  if (std::fwrite(data, 1, n, raw_) != n) return fail(dir_ + "/raw.bin: write failed: " + std::strerror(errno));
  char line[96];
  char* p = putDouble(line, line + 64, host_time_s);
  *p++ = ',';
  p = putInt(p, line + 80, raw_offset_);
  *p++ = ',';
  p = putInt(p, line + 95, n);
  *p++ = '\n';
  const auto len = static_cast<std::size_t>(p - line);
  if (std::fwrite(line, 1, len, chunks_) != len) return fail(dir_ + "/raw_chunks.csv: write failed");
  raw_offset_ += n;
  metadata_.counters.raw_bytes = raw_offset_;
  return true;
}

bool RunWriter::writeEvent(double host_time_s, double device_time_s, std::string_view kind, std::string_view detail) {
  if (!ok() || closed_) return false;
  // Keep the detail one CSV field: no commas or newlines.
  std::string clean(detail);
  for (char& c : clean) {
    if (c == ',' || c == '\n' || c == '\r') c = ';';
  }
  char a[40], b[40];
  *putDouble(a, a + 39, host_time_s) = '\0';
  *putDouble(b, b + 39, device_time_s) = '\0';
  if (std::fprintf(events_, "%s,%s,%.*s,%s\n", a, b, static_cast<int>(kind.size()), kind.data(), clean.c_str()) < 0) {
    return fail(dir_ + "/events.csv: write failed");
  }
  if (kind == "link_lost") ++metadata_.counters.link_losses;
  return true;
}

bool RunWriter::flush() {
  if (!ok()) return false;
  for (std::FILE* f : {samples_, raw_, chunks_, events_}) {
    if (f && std::fflush(f) != 0) return fail(dir_ + ": flush failed: " + std::strerror(errno));
  }
  if (metadata_dirty_) {
    metadata_dirty_ = false;
    if (!writeRunMetadata(dir_, metadata_, error_)) return false;
  }
  return true;
}

bool RunWriter::close() {
  if (closed_) return ok();
  closed_ = true;
  bool good = ok();
  for (std::FILE** f : {&samples_, &raw_, &chunks_, &events_}) {
    if (!*f) continue;
    if (std::fflush(*f) != 0 || ::fsync(::fileno(*f)) != 0) good = fail(dir_ + ": flush failed: " + std::strerror(errno));
    if (std::fclose(*f) != 0) good = fail(dir_ + ": close failed: " + std::strerror(errno));
    *f = nullptr;
  }
  if (!good) return false;
  metadata_.state = "closed";
  metadata_.closed_utc = utcNowIso8601();
  return writeRunMetadata(dir_, metadata_, error_);
}

}  // namespace sd
