#pragma once
// Reader for generic delimited text (comma, tab or blanks; '#' comments): one sample per row, columns
// named by a header line (or the last '#' comment line before the data, EuRoC style), see
// csv_columns.hpp. The header can be replaced and units overridden (ReaderOptions::columns, *_unit).
// Rows hold rates (gyro/accel) or increments (dtheta/dvel); accelerations are specific force unless
// the options say the file is negated.

#include <string>

#include "core/io/csv_columns.hpp"
#include "core/io/text_line_parser.hpp"
#include "core/io/text_sample_reader.hpp"
#include "core/nav/units.hpp"

namespace sd {

struct CsvOptions {
  ErrorPolicy policy = ErrorPolicy::SkipAndCount;
  double g_m_s2 = units::kStandardGravity_m_s2;
  bool negate_accel = false;
  std::string columns;  // replaces the header when not empty
  UnitOverrides units;
};

class CsvReader : public TextSampleReader {
 public:
  CsvReader(const std::string& path, const CsvOptions& options);
  const ColumnMap& columns() const { return parser_.map(); }

 protected:
  Row parseLine(std::string_view line, ImuSample& s, std::string& reason) override;

 private:
  void readHeader(const std::string& path, const CsvOptions& options);

  TextLineParser parser_;  // the row parsing the live text source shares
  std::uint64_t data_line_ = 0;  // first data line (1-based)
};

}  // namespace sd
