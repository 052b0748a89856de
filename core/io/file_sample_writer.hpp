#pragma once
// Base of the file writers: owns the output (core/io/output_file.hpp: "-" is stdout, a file appears only
// when close() commits it), turns stdio failures into error().

#include <cstdio>
#include <string>

#include "core/io/output_file.hpp"
#include "core/io/sample_writer.hpp"

namespace sd {

class FileSampleWriter : public SampleWriter {
 public:
  ~FileSampleWriter() override;
  FileSampleWriter(const FileSampleWriter&) = delete;
  FileSampleWriter& operator=(const FileSampleWriter&) = delete;
  bool ok() const { return file_ != nullptr && error_.empty(); }
  bool close() override;

 protected:
  FileSampleWriter(const std::string& path, bool binary);
  // Records a failed stdio call (n < 0 or short write); returns ok().
  bool check(bool good);
  std::FILE* file_ = nullptr;  // out_.get() while open
  std::string path_;

 private:
  OutputFile out_;
};

// Rates of a sample for writers of rate formats: the source's, or the increments' interval means.
inline void sampleRates(const ImuSample& s, Eigen::Vector3d& gyro_rad_s, Eigen::Vector3d& accel_m_s2) {
  if (s.has(sample_flags::kHasRates) || !(s.dt_s > 0.0)) {
    gyro_rad_s = s.gyro_rad_s;
    accel_m_s2 = s.accel_m_s2;
  } else {
    gyro_rad_s = s.dtheta_rad / s.dt_s;
    accel_m_s2 = s.dvel_m_s / s.dt_s;
  }
}

}  // namespace sd
