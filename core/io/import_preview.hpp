#pragma once
// What the window shows before it reads a delimited text file it cannot map by itself (issue 20): the
// columns as the reader understood them, their units, the sample rate the stamps give and the axis
// gravity lies on, so the operator can confirm or correct the mapping. Core only (no Qt), so the
// dialog (ui/import_dialog.hpp) stays a view and the rules stay tested here.

#include <string>
#include <vector>

#include "core/io/csv_columns.hpp"
#include "core/io/reader_factory.hpp"

namespace sd {

// One column as the operator sees it and may set it.
struct ImportColumn {
  std::string name;  // from the header (two header rows combined), or "column K"
  Quantity quantity = Quantity::Ignore;
  int axis = 0;      // x, y, z = 0, 1, 2 for gyro and accel
  std::string unit;  // as the header gave it, or the SI unit assumed ("" for ignored columns)
};

struct ImportPreview {
  std::string format;        // what detection says ("csv", ...), or "csv" for text it could not tell
  bool needs_mapping = false;  // the file cannot be read as it is: show the preview
  std::string problem;       // the reader's reason, when needs_mapping
  std::vector<ImportColumn> columns;
  std::vector<std::vector<std::string>> rows;  // the first data rows, as text (at most 5)
  double stamp_rate_hz = 0.0;  // 1 / median step of the time column over the first rows; 0 without one
  std::string gravity_axis;    // "+z", "-x", ...: the axis the mean specific force of the first rows
                               // lies along in the file's own axes; empty when unknown
  std::uint64_t first_data_line = 0;
};

// Inspects `path` (the first ~1000 rows) under `options`.
ImportPreview previewImport(const std::string& path, const ReaderOptions& options);

// The `columns` text (csv_columns.hpp syntax) that makes the reader take `columns` as given; time in
// `time_unit`, rates in `gyro_unit`, accelerations in `accel_unit`.
std::string columnsSpec(const std::vector<ImportColumn>& columns, const std::string& time_unit,
                        const std::string& gyro_unit, const std::string& accel_unit);

}  // namespace sd
