#pragma once
// A ReportData from the rows of an export or a session (docs/export.md): the summary (input, device,
// versions, processing, initial state, then the solution rows of ReportCollector), calibration and
// detector settings (run.json sections when present, then what the pipeline used), health counters
// and the error budget from the still start. No Qt: the command line and the GUI both call it.

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/io/export_run.hpp"
#include "core/pipeline/pipeline.hpp"
#include "report/report_data.hpp"

namespace sd::report {

// What the report says about the input besides the rows: the run's metadata (empty for a plain file),
// the pipeline that made the rows, the still start (for the error budget) and the reader's counts.
struct ReportInputs {
  std::string input;
  bool is_run;
  std::string format;  // of a plain file; empty: not shown
  const RunJsonContent& meta;
  const Pipeline& pipeline;
  std::string aiding_name;
  bool smooth;
  const std::vector<ImuSample>& rest;  // the still start (rest_capture_s)
  const std::vector<ExportAnnotation>& annotations;
  std::uint64_t rejected, warnings, samples;
  double from_s, to_s;
};

ReportData buildReportData(const ReportInputs& in, ReportCollector& collector);

// For the window (File > Export > PDF): runs `samples` through a Pipeline with `options` (RTS-smoothed
// when `smooth` and aided) and builds the report of the rows with time_s in [from_s, to_s]. `source`
// names the file or port. The still start for the error budget is the first options.rest_capture_s.
// `run`: the run folder's metadata (readRunSession: run.json with the journal folded in) when the
// samples are a live session's or a run's, so the report carries its device, recorder counters,
// calibration and thresholds; nullptr for a plain file.
ReportData reportFromSamples(std::span<const ImuSample> samples, const PipelineOptions& options, bool smooth,
                             const std::vector<ExportAnnotation>& annotations, const std::string& source,
                             double from_s = -std::numeric_limits<double>::infinity(),
                             double to_s = std::numeric_limits<double>::infinity(),
                             const RunJsonContent* run = nullptr);

}  // namespace sd::report
