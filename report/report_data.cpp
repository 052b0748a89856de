#include "report/report_data.hpp"

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/io/nav_csv_writer.hpp"
#include "core/nav/geodesy.hpp"
#include "core/nav/units.hpp"

namespace sd::report {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  // No "-0.000": a value that rounds to zero prints as zero.
  if (buf[0] == '-' && std::strspn(buf + 1, "0.") == std::strlen(buf + 1)) return buf + 1;
  return buf;
}

void ReportCollector::add(const PipelineOutput& o) {
  const OutputAttitudeDeg a = outputAttitudeDeg(tracker_.update(o.nav.C_n_b));
  const Eigen::Vector3d ned = nedFromGeodetic(o.nav.position(), start_.position());
  Series& s = series_;
  // Across a gap the path is unknown: no distance is counted for it.
  if (!s.time_s.empty() && o.gap_before_s > 0.0) s.gaps.emplace_back(s.time_s.back(), o.nav.time_s);
  else if (!s.time_s.empty()) distance_m_ += std::hypot(ned.x() - s.north_m.back(), ned.y() - s.east_m.back());
  s.time_s.push_back(o.nav.time_s);
  s.roll_deg.push_back(a.roll);
  s.pitch_deg.push_back(a.pitch);
  s.yaw_deg.push_back(a.yaw);
  s.vel_n_m_s.push_back(o.nav.vel_n_m_s.x());
  s.vel_e_m_s.push_back(o.nav.vel_n_m_s.y());
  s.vel_d_m_s.push_back(o.nav.vel_n_m_s.z());
  s.north_m.push_back(ned.x());
  s.east_m.push_back(ned.y());
  s.down_m.push_back(ned.z());
  s.sigma_n_m.push_back(o.sigma_pos_ned_m.x());
  s.sigma_e_m.push_back(o.sigma_pos_ned_m.y());
  s.sigma_d_m.push_back(o.sigma_pos_ned_m.z());
  s.lat_deg.push_back(units::radToDeg(o.nav.lat_rad));
  s.lon_deg.push_back(units::radToDeg(o.nav.lon_rad));
  s.height_m.push_back(o.nav.height_m);
  stationary_rows_ += o.stationary ? 1 : 0;
  zupt_rows_ += o.zupt ? 1 : 0;
  last_ = o;
}

void ReportCollector::finish(ReportData& data, bool aided) {
  const Series& s = series_;
  auto row = [&](std::string key, std::string value) { data.summary.push_back({std::move(key), std::move(value)}); };
  if (s.time_s.empty()) {
    row("samples", "0 (nothing in the time range)");
  } else {
    const std::size_t n = s.time_s.size() - 1;
    row("time range", fixed(s.time_s.front(), 3) + " .. " + fixed(s.time_s.back(), 3) + " s (device time)");
    row("duration", fixed(s.time_s.back() - s.time_s.front(), 3) + " s");
    row("samples", std::to_string(s.time_s.size()));
    row("distance travelled", fixed(distance_m_, 3) + " m (horizontal path length)");
    if (!s.gaps.empty()) {
      double total = 0.0;
      for (const auto& [a, b] : s.gaps) total += b - a;
      row("link gaps", std::to_string(s.gaps.size()) + ", " + fixed(total, 3) +
                           " s in all (grey in the plots; not integrated, the uncertainty grown across them)");
    }
    const double horiz = std::hypot(s.north_m[n], s.east_m[n]);
    row("final offset from start", "N " + fixed(s.north_m[n], 3) + " m, E " + fixed(s.east_m[n], 3) + " m, D " +
                                       fixed(s.down_m[n], 3) + " m (horizontal " + fixed(horiz, 3) + " m)");
    row("final position", "lat " + fixed(s.lat_deg[n], 9) + " deg, lon " + fixed(s.lon_deg[n], 9) + " deg, h " +
                              fixed(s.height_m[n], 3) + " m");
    if (aided && std::isfinite(last_.sigma_pos_ned_m.x())) {
      row("final position 1-sigma", "N " + fixed(last_.sigma_pos_ned_m.x(), 3) + " m, E " +
                                        fixed(last_.sigma_pos_ned_m.y(), 3) + " m, D " +
                                        fixed(last_.sigma_pos_ned_m.z(), 3) + " m");
    } else {
      row("final position 1-sigma", "not available (unaided: no filter covariance)");
    }
    row("final velocity", "N " + fixed(s.vel_n_m_s[n], 4) + ", E " + fixed(s.vel_e_m_s[n], 4) + ", D " +
                              fixed(s.vel_d_m_s[n], 4) + " m/s");
    row("final attitude", "roll " + fixed(s.roll_deg[n], 3) + ", pitch " + fixed(s.pitch_deg[n], 3) + ", yaw " +
                              fixed(s.yaw_deg[n], 3) + " deg");
    if (aided && std::isfinite(last_.sigma_yaw_rad)) {
      row("final yaw 1-sigma", fixed(units::radToDeg(last_.sigma_yaw_rad), 3) + " deg");
    }
  }
  data.series = std::move(series_);
  series_ = {};
}

}  // namespace sd::report
