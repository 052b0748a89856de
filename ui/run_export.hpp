#pragma once
// File > Export from the window: the session's samples through the Pipeline (the window's settings)
// into core/io's ExportCsvWriter, the same writer and columns as `strapdown export`, with the window's
// annotations in the event column; optionally a JSON file with the settings, initial state and
// annotations. The whole run is processed; only rows with time_s in [from_s, to_s] are written.
// No widgets: runs on any thread.
//
// PDF: exportPdf (report/: the same report as `strapdown export --pdf`) is the window's PdfExporter;
// tests may swap it (MainWindow::setPdfExporter). The dialog offers PDF only when one is set.

#include <QString>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <vector>

#include "core/nav/imu_sample.hpp"
#include "core/pipeline/pipeline.hpp"
#include "ui/annotation_model.hpp"
#include "ui/sample_log.hpp"

namespace sd::ui {

struct RunExportRequest {
  QString csv_path;
  QString json_path;  // empty: no metadata file
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  PipelineOptions options;
  SharedSamples samples;
  std::vector<Annotation> annotations;
  QString source;  // file or port, for the header
  QString axes;    // the sensor -> body axes SPEC the samples were read with (empty: none)
  // The run folder of a live session or of a reopened run (empty for a plain file): the report and
  // the JSON carry its device, recorder counters, calibration and thresholds (run.json + journal).
  QString run_dir;
};

struct RunExportResult {
  bool ok = false;
  QString error;
  std::uint64_t rows = 0;
  std::uint64_t samples = 0;
};

RunExportResult exportRun(const RunExportRequest& request);

// The PDF hook: the same request (csv_path unused) plus the PDF's path.
struct PdfExportRequest {
  RunExportRequest run;
  QString pdf_path;
};
using PdfExporter = std::function<bool(const PdfExportRequest& request, QString& error)>;
bool exportPdf(const PdfExportRequest& request, QString& error);

// The report's plots as PNG or SVG files into the folder `dir` (pdf_path unused), as
// `strapdown export --png/--svg`.
bool exportPlotImages(const PdfExportRequest& request, const QString& dir, bool svg, QString& error);
// The track (one point per 0.1 s) with the annotations, as `strapdown export --kml/--gpx`.
bool exportTrack(const RunExportRequest& request, const QString& path, bool kml, QString& error);

}  // namespace sd::ui
