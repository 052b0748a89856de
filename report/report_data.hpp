#pragma once
// What a run report shows (docs/export.md): plain data, no Qt, so the command line and the GUI fill it
// the same way. ReportCollector turns the exported rows (sample + pipeline output) into the plotted
// series and the solution summary; the caller adds the metadata sections (input, device, calibration,
// detector settings, counters) and the error budget.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/calib/error_budget.hpp"
#include "core/nav/nav_state.hpp"
#include "core/nav/rotation.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd::report {

struct KeyValue {
  std::string key, value;
};

struct Section {
  std::string title;
  std::vector<KeyValue> rows;
  std::string note;  // a sentence under the table (where the values come from)
};

struct Annotation {
  double start_s = 0.0;  // device time
  double end_s = 0.0;    // == start_s for an instant marker
  std::string label;
};

// One entry per exported row, device time order. Attitude as the solution files print it (roll
// (-180, 180], yaw [0, 360) deg); position as north/east/down offsets from the start state.
struct Series {
  std::vector<double> time_s;
  std::vector<double> roll_deg, pitch_deg, yaw_deg;
  std::vector<double> vel_n_m_s, vel_e_m_s, vel_d_m_s;
  std::vector<double> north_m, east_m, down_m;
  std::vector<double> sigma_n_m, sigma_e_m, sigma_d_m;  // NaN without aiding
  std::vector<double> lat_deg, lon_deg, height_m;
  // Link gaps: [last row before, first row after] in device time. Plots break their lines there.
  std::vector<std::pair<double, double>> gaps;
};

struct ReportData {
  std::string title = "Strapdown Studio run report";
  std::string subtitle;               // the input
  std::vector<KeyValue> summary;      // page 1 table
  Series series;
  std::vector<Annotation> annotations;
  std::vector<Section> sections;      // calibration, detector settings, health counters, ...
  ErrorBudgetInputs budget_inputs;
  std::vector<ErrorBudgetRow> budget;  // empty: no error budget section
  std::string budget_note;
  std::string footer;                 // software version and export time
};

// Collects the rows of an export. `start` is the pipeline's initial state (the origin of the offsets).
class ReportCollector {
 public:
  explicit ReportCollector(const NavState& start) : start_(start) {}
  void add(const PipelineOutput& o);
  const Series& series() const { return series_; }
  std::size_t rows() const { return series_.time_s.size(); }
  std::size_t stationaryRows() const { return stationary_rows_; }
  std::size_t zuptRows() const { return zupt_rows_; }
  const PipelineOutput& last() const { return last_; }  // the newest row (biases, threshold at the end)
  // Horizontal path length over the collected rows, sum of the steps between rows [m].
  double distance_m() const { return distance_m_; }
  // Appends the solution rows to `data.summary` (duration, samples, distance, final position, velocity
  // and attitude, with the filter's 1-sigma when aided) and moves the series into `data`.
  void finish(ReportData& data, bool aided);

 private:
  NavState start_;
  Series series_;
  EulerTracker tracker_;
  double distance_m_ = 0.0;
  std::size_t stationary_rows_ = 0, zupt_rows_ = 0;
  PipelineOutput last_;
};

// "1.234" with `decimals` places (printf %.*f), for table cells.
std::string fixed(double v, int decimals);

}  // namespace sd::report
