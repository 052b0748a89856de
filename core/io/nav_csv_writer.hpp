#pragma once
// Writes navigation solutions as CSV, one row per epoch, full precision. Columns (degrees, metres, m/s):
//   time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,yaw_deg
// followed by any extra columns the caller registers (stationary flag, 1-sigma values, ...).
// Attitude comes from an EulerTracker (continuous through pitch loops); roll is then wrapped to
// (-180, 180] deg and yaw to [0, 360) deg, the conventions of the reference truth files.

#include <cstdio>
#include <string>
#include <vector>

#include "core/io/output_file.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/rotation.hpp"

namespace sd {

// The attitude as the solution files print it: degrees, roll wrapped to (-180, 180], pitch as is, yaw
// to [0, 360).
struct OutputAttitudeDeg {
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};
OutputAttitudeDeg outputAttitudeDeg(const EulerAngles& e);

// The last guard before a file: a solution with a non-finite time, position, velocity or attitude is
// never written (it would be garbage reported as success). False with `why` naming the time.
bool finiteSolution(const NavState& s, std::string& why);

class NavCsvWriter {
 public:
  // Opens `path` for writing ("-" is stdout). Check ok() / error().
  NavCsvWriter(const std::string& path, std::vector<std::string> extra_columns = {});
  ~NavCsvWriter();
  NavCsvWriter(const NavCsvWriter&) = delete;
  NavCsvWriter& operator=(const NavCsvWriter&) = delete;

  bool ok() const { return file_ != nullptr && !failed_; }
  const std::string& error() const { return error_; }

  // Writes one row; `extra` must hold one value per extra column (printed with %.9g; NaN there means
  // "not defined", e.g. a 1-sigma without aiding). A non-finite solution fails the file (finiteSolution).
  void write(const NavState& s, const std::vector<double>& extra = {});
  // Flushes, closes and renames the file into place; returns false (with error()) when anything failed
  // to reach the disk. Without close() (an error path) the destructor leaves no file behind.
  bool close();

 private:
  OutputFile out_;
  std::FILE* file_ = nullptr;  // out_.get() while open
  bool failed_ = false;
  std::string path_, error_;
  EulerTracker tracker_;
  std::size_t extra_count_ = 0;
};

}  // namespace sd
