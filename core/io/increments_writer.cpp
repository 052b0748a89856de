#include "core/io/increments_writer.hpp"

namespace sd {

IncrementsWriter::IncrementsWriter(const std::string& path, const WriterOptions& options)
    : FileSampleWriter(path, false) {
  if (!ok()) return;
  check(std::fputs("# time_s dtheta_x_rad dtheta_y_rad dtheta_z_rad dvel_x_m_s dvel_y_m_s dvel_z_m_s\n", file_) >= 0);
  check(std::fputs("# body frame FRD (x forward, y right, z down); each row is the increment over (previous time, this time]\n",
                   file_) >= 0);
  for (const auto& c : options.header_comments) check(std::fprintf(file_, "# %s\n", c.c_str()) >= 0);
}

bool IncrementsWriter::write(const ImuSample& s) {
  if (!ok()) return false;
  return check(std::fprintf(file_, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.time_s, s.dtheta_rad.x(),
                            s.dtheta_rad.y(), s.dtheta_rad.z(), s.dvel_m_s.x(), s.dvel_m_s.y(), s.dvel_m_s.z()) >= 0);
}

}  // namespace sd
