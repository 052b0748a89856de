#pragma once
// Annotated export (docs/export.md): the pieces of `strapdown export` that need no command line.
//   - readRunJson: run.json -> annotations, initial state and "key = value" lines for the header
//   - assignEvents: annotation labels per sample (instant markers on the nearest sample, ranges on
//     every sample inside [start, end])
//   - ExportCsvWriter: one row per sample, columns chosen from exportColumnNames(), units in every
//     header name, numbers in shortest round-trip form (std::to_chars) so they read back exactly.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/io/export_json.hpp"
#include "core/io/output_file.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/rotation.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd {

struct ExportAnnotation {
  double start_s = 0.0;  // device time
  double end_s = 0.0;    // == start_s for an instant marker
  std::string label;
};

struct RunJsonContent {
  JsonValue root;
  std::vector<ExportAnnotation> annotations;
  bool has_initial = false;
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  double vel_n_m_s[3] = {0.0, 0.0, 0.0};
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
};

// Reads `path` (a run.json). Annotations are {time_s, text} (the recorder's) or {start_s, end_s,
// label} (the GUI's ranges). False with `error` = "path: reason".
bool readRunJson(const std::string& path, RunJsonContent& out, std::string& error);

// Labels for each of `times_s` (sorted ascending), percent-encoded so a label never splits a field:
// blanks, ',', ';', '%', quotes and control characters become %XX ("stop, then go" ->
// "stop%2C%20then%20go"). Several labels on one sample are joined by "; " (encoded "%3B%20").
std::vector<std::string> assignEvents(const std::vector<double>& times_s, const std::vector<ExportAnnotation>& annotations);
// The label text back from an event field (undoes the %XX encoding).
std::string decodeEventLabel(const std::string& field);

// Every column the exporter can write, in the default order.
const std::vector<std::string>& exportColumnNames();
// Default columns: all, without host_time_s when the input has no host clock and without the 1-sigma
// columns when the run is not aided.
std::vector<std::string> defaultExportColumns(bool has_host_time, bool aided);

struct ExportRow {
  const ImuSample* sample = nullptr;
  double host_time_s = std::nan("");
  const PipelineOutput* output = nullptr;
  const std::string* event = nullptr;
};

class ExportCsvWriter {
 public:
  // Validates `columns` (error names the unknown one) and opens `path` ("-" is stdout; "" opens
  // nothing: ok() is false, error() empty when the columns are valid).
  ExportCsvWriter(const std::string& path, std::vector<std::string> columns);
  ~ExportCsvWriter();
  ExportCsvWriter(const ExportCsvWriter&) = delete;
  ExportCsvWriter& operator=(const ExportCsvWriter&) = delete;

  bool ok() const { return file_ != nullptr && !failed_; }
  const std::string& error() const { return error_; }

  // '# ' comment lines, then the header. Call once before the first row.
  void writeHeader(const std::vector<std::string>& comments);
  // Rows must come in time order (attitude goes through an EulerTracker, continuous through loops).
  void write(const ExportRow& row);
  // Commits the file (renamed into place); without it the destructor leaves no file behind.
  bool close();

 private:
  OutputFile out_;
  std::FILE* file_ = nullptr;  // out_.get() while open
  bool failed_ = false;
  std::string path_, error_;
  std::vector<int> ids_;
  std::vector<std::string> columns_;
  EulerTracker tracker_;
  std::string line_;
};

}  // namespace sd
