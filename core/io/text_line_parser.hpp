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

  // Maps `names` (a header, or the operator's --columns). With sample_rate_hz > 0 a missing time
  // column is allowed (the caller times the rows: countTimed()). False with `error`.
  bool setColumns(const std::vector<std::string>& names, UnitOverrides units, double g_m_s2, double sample_rate_hz,
                  std::string& error);
  // A map built elsewhere (the csv reader's, from mapColumns).
  void setMap(const ColumnMap& map) {
    map_ = map;
    fields_ = map.columns.size();
  }
  void setNegateAccel(bool negate) { accel_sign_ = negate ? -1.0 : 1.0; }
  bool mapped() const { return fields_ > 0; }
  const ColumnMap& map() const { return map_; }
  std::size_t fieldCount() const { return fields_; }
  // True when the rows have no time column: time_s is then the counter column's value (or 0), and the
  // caller times them from the rate (TextSampleReader's TimeBase, TextStreamDecoder's row count).
  bool countTimed() const { return mapped() && map_.time < 0; }

  // Parses a trimmed, non-comment line. Data: `s` holds time_s (the stamp, else the counter, else 0)
  // and rates (or increments), temperature and event flags. Bad: `reason` says which column and why
  // ("column 3: not a number: 'x'").
  Result parse(std::string_view line, ImuSample& s, std::string& reason) const;

 private:
  ColumnMap map_;
  std::size_t fields_ = 0;  // columns a row must have
  double accel_sign_ = 1.0;
};

}  // namespace sd
