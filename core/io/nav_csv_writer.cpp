#include "core/io/nav_csv_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>

#include "core/io/output_file.hpp"
#include "core/nav/units.hpp"

namespace sd {

OutputAttitudeDeg outputAttitudeDeg(const EulerAngles& e) {
  double yaw = std::fmod(units::radToDeg(e.yaw_rad), 360.0);
  if (yaw < 0.0) yaw += 360.0;
  if (yaw >= 360.0) yaw -= 360.0;  // fmod of -tiny + 360 rounds to 360
  return {units::radToDeg(wrapPi(e.roll_rad)), units::radToDeg(e.pitch_rad), yaw};
}

NavCsvWriter::NavCsvWriter(const std::string& path, std::vector<std::string> extra_columns)
    : path_(path), extra_count_(extra_columns.size()) {
  if (!out_.open(path)) {
    error_ = out_.error();
    return;
  }
  file_ = out_.get();
  std::string header = "time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg";
  for (const auto& c : extra_columns) header += "," + c;
  header += '\n';
  if (std::fputs(header.c_str(), file_) < 0) failed_ = true;
}

NavCsvWriter::~NavCsvWriter() = default;

bool finiteSolution(const NavState& s, std::string& why) {
  if (std::isfinite(s.time_s) && std::isfinite(s.lat_rad) && std::isfinite(s.lon_rad) && std::isfinite(s.height_m) &&
      s.vel_n_m_s.allFinite() && s.C_n_b.allFinite())
    return true;
  char buf[160];
  std::snprintf(buf, sizeof buf, "the solution is not finite at %.9g s (it diverged): nothing is written", s.time_s);
  why = buf;
  return false;
}

void NavCsvWriter::write(const NavState& s, const std::vector<double>& extra) {
  if (!ok()) return;
  if (!finiteSolution(s, error_)) {
    failed_ = true;
    return;
  }
  const OutputAttitudeDeg a = outputAttitudeDeg(tracker_.update(s.C_n_b));
  // Latitude and longitude to 1e-12 deg (0.1 um); heights to 1 um; velocities to 1 nm/s.
  int n = std::fprintf(file_, "%.9f,%.12f,%.12f,%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", s.time_s,
                       units::radToDeg(s.lat_rad), units::radToDeg(s.lon_rad), s.height_m, s.vel_n_m_s.x(),
                       s.vel_n_m_s.y(), s.vel_n_m_s.z(), a.roll, a.pitch, a.yaw);
  for (std::size_t i = 0; i < extra_count_; ++i) {
    n |= std::fprintf(file_, ",%.9g", i < extra.size() ? extra[i] : std::nan(""));
  }
  if (n < 0 || std::fputc('\n', file_) == EOF) failed_ = true;
}

bool NavCsvWriter::close() { return closeOutput(out_, file_, failed_, error_); }

}  // namespace sd
