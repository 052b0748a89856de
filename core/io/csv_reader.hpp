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
  // The nominal sample rate (0: unknown). With it, a file without a time column takes its time from
  // the row index, one with a sample counter from the counter, and one whose stamps are coarser or
  // more irregular than 1/rate from the index (said once, with counts).
  double sample_rate_hz = 0.0;
  PlausibleRange range;
};

class CsvReader : public TextSampleReader {
 public:
  CsvReader(const std::string& path, const CsvOptions& options);
  const ColumnMap& columns() const { return map_; }

 protected:
  Row parseLine(std::string_view line, ImuSample& s, std::string& reason) override;

 private:
  void readHeader(const std::string& path, const CsvOptions& options);
  // With a sample rate and a time column: true when the stamps of the first rows are too coarse or
  // irregular for it (more than 1 % of the steps repeat a stamp or are off 1/rate by over 10 %).
  bool stampsTooRough(const std::string& path, double rate_hz);
  // The first `count` time stamps as the file writes them (before any unit).
  std::vector<double> firstStamps(const std::string& path, std::size_t count) const;
  // A time column without a unit: seconds, or ms / us / ns by its step (timeUnitFromStep), said once.
  void guessTimeUnit(const std::string& path, const std::string& name);

  ColumnMap map_;
  TextLineParser parser_;  // parses the rows with map_: the same code as the live text source
  std::uint64_t data_line_ = 0;  // first data line (1-based)
};

}  // namespace sd
