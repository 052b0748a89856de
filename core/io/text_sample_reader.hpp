#pragma once
// What every row-per-sample text reader shares (GyroView, delimited text): the streaming line loop,
// the first row's interval (taken equal to the second's), the time rules of RowSequencer (time order,
// gap flags, the rate <-> increment rule) and the sign-convention check. Subclasses parse one line.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/io/line_reader.hpp"
#include "core/io/row_sequencer.hpp"
#include "core/io/sample_reader.hpp"
#include "core/io/sign_check.hpp"

namespace sd {

class TextSampleReader : public SampleReader {
 public:
  bool next(ImuSample& out) final;

 protected:
  TextSampleReader(const std::string& path, ErrorPolicy policy);

  enum class Row { Data, Skip, Bad };
  // Parses one line (without its terminator) into `s`: time_s and either rates (gyro_rad_s,
  // accel_m_s2, when ratesFormat()) or increments. Skip for headers, comments and blank lines; Bad with
  // `reason` for a rejected line.
  virtual Row parseLine(std::string_view line, ImuSample& s, std::string& reason) = 0;

  void setRatesFormat(bool rates) { rates_ = rates; }
  void enableSignCheck(bool negated, double g_m_s2) { sign_check_.emplace(negated, g_m_s2); }
  LineReader lines_;

 private:
  struct Row_ {
    ImuSample s;
    std::uint64_t line = 0, offset = 0;
  };
  bool readRow(Row_& r);
  void finish(Row_& r);

  bool rates_ = true;
  std::optional<SignCheck> sign_check_;
  Row_ pending_;
  bool have_pending_ = false;
  RowSequencer sequencer_;  // time order, intervals, gaps: shared with the live text source
};

}  // namespace sd
