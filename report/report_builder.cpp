#include "report/report_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/calib/bias_capture.hpp"
#include "core/calib/error_budget.hpp"
#include "core/io/export_json.hpp"
#include "core/io/nav_csv_writer.hpp"
#include "core/io/run_format.hpp"
#include "core/nav/rotation.hpp"
#include "core/nav/units.hpp"

namespace sd::report {

namespace {
std::string g6(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string triple(const Eigen::Vector3d& v, double scale, const char* unit) {
  return g6(v.x() * scale) + ", " + g6(v.y() * scale) + ", " + g6(v.z() * scale) + " " + unit;
}
// run.json section `key` as rows ("a.b = value" -> {"a.b", "value"}); empty when absent or empty.
std::vector<KeyValue> sectionRows(const RunJsonContent& meta, const std::string& key) {
  std::vector<KeyValue> rows;
  const JsonValue* v = meta.root.find(key);
  if (!v || (v->type == JsonValue::Type::Object && v->members.empty())) return rows;
  std::vector<std::string> lines;
  flattenJson(*v, key, lines);
  for (const auto& l : lines) {
    const auto eq = l.find(" = ");
    rows.push_back({l.substr(0, eq), eq == std::string::npos ? "" : l.substr(eq + 3)});
  }
  return rows;
}
}  // namespace

ReportData buildReportData(const ReportInputs& in, ReportCollector& collector) {
  const PipelineOptions& opt = in.pipeline.options();
  const bool aided = opt.aiding != AidingMode::None;
  ReportData d;
  d.subtitle = in.input + (in.is_run           ? " (run folder)"
                           : in.format.empty() ? ""
                                               : " (file, format " + in.format + ")");
  d.footer = "strapdown " + std::string(STRAPDOWN_VERSION) + ", exported " + utcNowIso8601();
  auto sum = [&](std::string k, std::string v) { d.summary.push_back({std::move(k), std::move(v)}); };
  sum("input", d.subtitle);
  if (const JsonValue* dev = in.meta.root.find("device"); dev && dev->type == JsonValue::Type::Object) {
    const std::string sn = dev->stringOr("serial_number", "");
    sum("device", dev->stringOr("protocol", "?") + " on " + dev->stringOr("port", "?") + ", serial number " +
                      (sn.empty() ? "unknown" : sn) + ", " + g6(dev->numberOr("baud", 0.0)) + " baud");
  } else {
    sum("device", in.is_run ? "not recorded in run.json" : "unknown (a plain file carries no device record)");
  }
  if (in.is_run) {
    sum("recorded", in.meta.root.stringOr("created_utc", "?") + " with strapdown " +
                        in.meta.root.stringOr("software_version", "?") + ", state " + in.meta.root.stringOr("state", "?"));
  }
  sum("software version", "strapdown " + std::string(STRAPDOWN_VERSION));
  sum("processing", "aiding " + in.aiding_name + (in.smooth ? " (RTS smoothed)" : "") + ", gravity " +
                        (opt.strapdown.gravity == GravityModel::Seed ? "seed" : "wgs84") +
                        (opt.strapdown.height_hold ? ", height hold" : ""));
  const OutputAttitudeDeg a0 = outputAttitudeDeg(eulerFromDcm(opt.initial.C_n_b));
  sum("initial state", "lat " + fixed(units::radToDeg(opt.initial.lat_rad), 9) + " deg, lon " +
                           fixed(units::radToDeg(opt.initial.lon_rad), 9) + " deg, h " +
                           fixed(opt.initial.height_m, 3) + " m; roll " + fixed(a0.roll, 3) +
                           ", pitch " + fixed(a0.pitch, 3) + ", yaw " + fixed(a0.yaw, 3) + " deg");
  sum("yaw convention", "heading from north, clockwise positive (body FRD in NED), 0..360 deg, as in the CSV "
                        "(the window's plot unwraps it through north)");
  if (std::isfinite(in.from_s) || std::isfinite(in.to_s)) {
    sum("rows exported", "device time in [" + g6(in.from_s) + ", " + g6(in.to_s) + "] s");
  }
  const PipelineOutput last = collector.last();
  const std::uint64_t rows = collector.rows(), stationary_rows = collector.stationaryRows(), zupt_rows = collector.zuptRows();
  collector.finish(d, aided);
  for (const auto& a : in.annotations) d.annotations.push_back({a.start_s, a.end_s, a.label});

  // Calibration: what the run recorded, then what this processing used.
  Section cal{"Calibration", sectionRows(in.meta, "calibration"), ""};
  cal.note = cal.rows.empty() ? "The run records no calibration; the values below are what the pipeline used."
                              : "run.json values as recorded with the run, then what the pipeline used.";
  const double dph = units::radPerSecToDegPerHour(1.0), mg = 1e3 / units::kStandardGravity_m_s2;
  cal.rows.push_back({"bias applied before processing", "gyro " + triple(opt.gyro_bias_rad_s, dph, "deg/h") +
                                                            "; accel " + triple(opt.accel_bias_m_s2, mg, "mg")});
  if (aided) {
    cal.rows.push_back({"gyro bias at the end (calibration + filter)", triple(last.gyro_bias_rad_s, dph, "deg/h")});
    cal.rows.push_back({"accel bias at the end (calibration + filter)", triple(last.accel_bias_m_s2, mg, "mg")});
  }
  d.sections.push_back(std::move(cal));

  // Detector settings.
  Section det{"Detector settings", sectionRows(in.meta, "thresholds"), ""};
  det.note = "Statistic < threshold means still; thresholds are set from the still start unless given.";
  if (aided && opt.residual_detector) {
    det.rows.push_back({"detector", "residual (specific force and rate against the solution)"});
    det.rows.push_back({"window", std::to_string(opt.residual.window) + " samples"});
    det.rows.push_back({"false alarm per window", g6(opt.residual.false_alarm)});
    det.rows.push_back({"minimum hold", g6(opt.residual.min_hold_s) + " s"});
    det.rows.push_back({"ZUPT look-ahead", g6(opt.zupt_lookahead_s) + " s"});
  } else {
    det.rows.push_back({"detector", "variance of rates and specific force over a window"});
    det.rows.push_back({"window", std::to_string(opt.detector.window) + " samples"});
    det.rows.push_back({"multiplier on the rest variance", g6(opt.detector.multiplier)});
  }
  det.rows.push_back({"still start (rest capture)", g6(opt.rest_capture_s) + " s"});
  det.rows.push_back({"threshold at the end (dimensionless)", g6(last.detection.threshold)});
  const double n = static_cast<double>(std::max<std::uint64_t>(rows, 1));
  det.rows.push_back({"stationary rows", std::to_string(stationary_rows) + " (" +
                                              fixed(100.0 * static_cast<double>(stationary_rows) / n, 1) + " %)"});
  if (aided) {
    det.rows.push_back({"rows with a zero-velocity update", std::to_string(zupt_rows)});
    const ImuNoise& noise = in.pipeline.noise();
    det.rows.push_back({"filter gyro white noise", triple(noise.gyro_white_rad_s_sqrt_hz, units::radToDeg(1.0) * 60.0, "deg/sqrt(h)")});
    det.rows.push_back({"filter accel white noise", triple(noise.accel_white_m_s2_sqrt_hz, 60.0, "m/s/sqrt(h)")});
  }
  d.sections.push_back(std::move(det));

  // Health counters.
  Section health{"Health counters", sectionRows(in.meta, "counters"), ""};
  health.note = in.is_run ? "run.json counters (written by the recorder), then what this export's reader saw."
                          : "What this export's reader saw (a plain file has no recorder counters).";
  health.rows.push_back({"samples read (dt > 0)", std::to_string(in.samples)});
  health.rows.push_back({"rows exported", std::to_string(rows)});
  health.rows.push_back({"rejected lines or packets", std::to_string(in.rejected)});
  health.rows.push_back({"reader warnings", std::to_string(in.warnings)});
  d.sections.push_back(std::move(health));

  // Error budget from the still start: bias uncertainty = standard error of the mean (batch means in
  // captureWindow), random walks = per-sample sigma * sqrt(dt) (white noise density).
  if (in.rest.size() >= 2) {
    const BiasCaptureResult cap = captureWindow(in.rest, 0, in.rest.size(), units::kStandardGravity_m_s2);
    const double dt_mean = (cap.t1_s - cap.t0_s) / static_cast<double>(in.rest.size());
    ErrorBudgetInputs& bi = d.budget_inputs;
    bi.gyro_bias_rad_s = cap.gyro_std_error_rad_s.norm() / std::sqrt(3.0);
    bi.accel_bias_m_s2 = cap.accel_std_error_m_s2.norm() / std::sqrt(3.0);
    bi.gyro_arw_rad_sqrt_s = cap.gyro_sigma_rad_s.norm() / std::sqrt(3.0) * std::sqrt(dt_mean);
    bi.accel_vrw_m_s_sqrt_s = cap.accel_sigma_m_s2.norm() / std::sqrt(3.0) * std::sqrt(dt_mean);
    std::vector<double> times = {10.0, 30.0, 60.0, 300.0};
    const auto& t = d.series.time_s;
    const double duration = t.empty() ? 0.0 : t.back() - opt.initial.time_s;
    if (duration > 0.0 && std::find(times.begin(), times.end(), std::round(duration)) == times.end()) {
      times.push_back(std::round(duration));
      std::sort(times.begin(), times.end());
    }
    d.budget = errorBudget(bi, times);
    d.budget_note = "Predicted unaided drift from the still start (first " + g6(cap.t1_s - cap.t0_s) + " s, " +
                    std::to_string(in.rest.size()) +
                    " samples): bias uncertainty = standard error of the mean, random walks = per-sample "
                    "sigma x sqrt(dt); the RMS over the axes. Short-time formulas of core/calib/error_budget.hpp "
                    "(valid well below the 84-minute Schuler period). With aiding the filter's 1-sigma applies.";
  }
  return d;
}

ReportData reportFromSamples(std::span<const ImuSample> samples, const PipelineOptions& options, bool smooth,
                             const std::vector<ExportAnnotation>& annotations, const std::string& source,
                             double from_s, double to_s, const RunJsonContent* run) {
  PipelineOptions o = options;
  const bool aided = o.aiding != AidingMode::None;
  smooth = smooth && aided;
  o.record_for_smoothing = smooth;
  std::vector<ImuSample> rest;
  std::uint64_t used = 0;
  const ImuSample* first = nullptr;
  for (const ImuSample& s : samples) {
    if (!(s.dt_s > 0.0)) continue;  // the Pipeline ignores these
    if (!first) {
      first = &s;
      o.initial.time_s = s.time_s - s.dt_s;
    }
    if (s.time_s - first->time_s < o.rest_capture_s) rest.push_back(s);
    ++used;
  }
  Pipeline pipeline(o);
  ReportCollector collector(o.initial);
  std::vector<PipelineOutput> kept;
  if (smooth) kept.push_back(pipeline.current());
  auto take = [&](const std::vector<PipelineOutput>& outs) {
    for (const PipelineOutput& out : outs) {
      if (smooth) kept.push_back(out);
      else if (out.nav.time_s >= from_s && out.nav.time_s <= to_s) collector.add(out);
    }
  };
  for (const ImuSample& s : samples) take(pipeline.push(s));
  take(pipeline.finish());
  if (smooth && pipeline.smooth(kept)) {
    for (std::size_t i = 1; i < kept.size(); ++i) {
      if (kept[i].nav.time_s >= from_s && kept[i].nav.time_s <= to_s) collector.add(kept[i]);
    }
  }
  static const RunJsonContent kNoRun;
  std::vector<ExportAnnotation> in_range;
  for (const auto& a : annotations) {
    if (a.end_s >= from_s && a.start_s <= to_s) in_range.push_back(a);
  }
  const std::string aiding_name = o.aiding == AidingMode::Zupt ? "zupt" : o.aiding == AidingMode::ZuptNhc ? "zupt+nhc" : "none";
  const ReportInputs in{source,   run != nullptr, "", run ? *run : kNoRun, pipeline, aiding_name, smooth, rest,
                        in_range, 0,              0,  used,              from_s,   to_s};
  return buildReportData(in, collector);
}

}  // namespace sd::report
