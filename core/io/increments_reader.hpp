#pragma once
// Reader for the increments layout of the reference data sets:
//   # comment lines
//   time_s dtheta_x dtheta_y dtheta_z [rad] dvel_x dvel_y dvel_z [m/s]   (FRD body)
// Each row is the increment over (previous time, this time]. The first row's interval is taken equal to
// the second's (so a file starting at 0.005 s with 200 Hz rows starts at t = 0). Time order, gaps and
// plausibility follow the rules every text reader shares (text_sample_reader.hpp).

#include <string>

#include "core/io/text_sample_reader.hpp"

namespace sd {

class IncrementsReader : public TextSampleReader {
 public:
  explicit IncrementsReader(const std::string& path, ErrorPolicy policy = ErrorPolicy::SkipAndCount);
  void setRange(const PlausibleRange& range) { setPlausibleRange(range); }

 protected:
  Row parseLine(std::string_view line, ImuSample& s, std::string& reason) override;
};

}  // namespace sd
