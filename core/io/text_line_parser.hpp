#pragma once
// One line of delimited text -> one sample, by a ColumnMap (csv_columns.hpp). The one place a data row
// of named columns is parsed: the csv file reader and the live text source (TextStreamDecoder) both
// call it, so the same line gives the same sample wherever it comes from.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/csv_columns.hpp"
#include "core/nav/imu_sample.hpp"

namespace sd {

class TextLineParser {
 public:
  enum class Result { Data, Skip, Bad };

  // Maps `names` (a header, or the operator's --columns). When the names have no time column and
  // sample_rate_hz > 0, rows are timed by their count instead (see parse). False with `error`.
  bool setColumns(const std::vector<std::string>& names, const UnitOverrides& units, double g_m_s2,
                  double sample_rate_hz, std::string& error);
  void setNegateAccel(bool negate) { accel_sign_ = negate ? -1.0 : 1.0; }
  bool mapped() const { return fields_ > 0; }
  const ColumnMap& map() const { return map_; }
  std::size_t fieldCount() const { return fields_; }
  // True when rows carry no time column and are timed as row_index / sample_rate_hz.
  bool countTimed() const { return count_timed_; }
  double sampleRate() const { return sample_rate_hz_; }

  // Parses a trimmed, non-comment line. Data: `s` holds time_s and rates (or increments), temperature
  // and event flags. Bad: `reason` says which column and why ("column 3: not a number: 'x'").
  // `row_index` is the row's position in the stream (count timing only).
  Result parse(std::string_view line, ImuSample& s, std::string& reason, std::uint64_t row_index = 0) const;

 private:
  ColumnMap map_;
  std::size_t fields_ = 0;  // columns a row must have
  double accel_sign_ = 1.0;
  bool count_timed_ = false;
  double sample_rate_hz_ = 0.0;
};

}  // namespace sd
