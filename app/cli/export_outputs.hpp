#pragma once
// The outputs of `strapdown export` besides the CSV, collected from the same rows: the track (KML, GPX;
// core/io/export_track.hpp) and, with the Qt build, the report's collector (report/report_builder.hpp
// turns it into the summary, calibration, detector settings, error budget and health counters).
// Included by cmd_export.cpp only.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/io/export_run.hpp"
#include "core/io/export_track.hpp"
#include "core/io/nav_csv_writer.hpp"
#include "core/io/run_format.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"
#include "core/pipeline/pipeline.hpp"
#ifdef STRAPDOWN_HAVE_REPORT
#include "report/pdf_report.hpp"
#include "report/report_builder.hpp"
#endif

namespace sd::cli {

struct ExportExtras {
  std::vector<TrackPoint> track;
#ifdef STRAPDOWN_HAVE_REPORT
  std::optional<report::ReportCollector> collector;
#endif

  void add(const PipelineOutput& o, [[maybe_unused]] const NavState& start, [[maybe_unused]] bool report, bool track_wanted) {
    if (track_wanted) {
      track.push_back({o.nav.time_s, units::radToDeg(o.nav.lat_rad), units::radToDeg(o.nav.lon_rad), o.nav.height_m,
                       o.gap_before_s > 0.0 && !track.empty()});
    }
#ifdef STRAPDOWN_HAVE_REPORT
    if (report) {
      if (!collector) collector.emplace(start);
      collector->add(o);
    }
#endif
  }
};


}  // namespace sd::cli
