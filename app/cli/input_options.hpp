#pragma once
// Options shared by the commands that read IMU files (process, convert, emulate, export): format, error
// policy, g, accelerometer sign, DMU ranges, delimited-text columns and units, the sensor -> body axes
// map (--axes: the reader applies it to every sample) -> ReaderOptions. Also in detect/align/allan/calibrate.
// Header-only so every cmd_<name>.cpp can use it without a CMake change.

#include <optional>
#include <ostream>
#include <set>
#include <string>

#include "app/cli/args.hpp"
#include "core/io/reader_factory.hpp"
#include "core/nav/axes_map.hpp"

namespace sd::cli {

inline const std::set<std::string> kInputOptions = {"format",     "on-error",  "g",         "accel-sign",
                                                    "rate-range", "accel-range", "rate-hz", "columns",
                                                    "time-unit",  "gyro-unit", "accel-unit", "axes",
                                                    "sample-rate", "max-rate", "max-accel"};

inline constexpr const char* kInputOptionsHelp =
    R"(input options:
  --format NAME        auto (default: detected from the content), gyroview, csv, increments, dmu
  --on-error POLICY    skip (count bad lines or packets and go on, default) or stop (at the first)
  --g M_S2             the g of accelerations given in g (default 9.80665; the seed used 9.8)
  --accel-sign SIGN    default (gyroview, dmu: negated; csv: specific force), negated (Crossbow:
                       specific force = -reading) or specific-force
  --rate-range DEG_S   dmu: rate full scale RR (default 100)
  --accel-range G      dmu: acceleration full scale GR (default 2)
  --rate-hz HZ         dmu: nominal packet rate for lost-packet detection (default 207)
  --columns NAMES      csv: comma-separated column names replacing the header, e.g.
                       "time [s],gx [deg/s],gy [deg/s],gz [deg/s],ax [g],ay [g],az [g]"
  --time-unit U        csv: s, ms, us or ns for the time column
  --gyro-unit U        csv: rad/s, deg/s or deg/h for the rate columns
  --accel-unit U       csv: m/s^2, g or mg for the acceleration columns
  --axes SPEC          sensor -> body (forward-right-down) axes: for body x,y,z the sensor axis with
                       sign, e.g. x,-y,-z for a z-up sensor (body y = -sensor y, body z = -sensor z);
                       rotations only (a reflection is refused); applied to rates and accelerations;
                       not to a run folder (its samples are in body axes already)
  --sample-rate HZ     csv: the nominal sample rate. Time then comes from the row index when the file
                       has no time column, from a sample counter column (PacketCounter, index, seq;
                       never taken as a time), or when the stamps are coarser or more irregular than
                       1/HZ (said once, with counts)
  --max-rate DEG_S     text formats: rows with a larger angular rate are bad rows (default 1e5)
  --max-accel M_S2     text formats: rows with a larger acceleration are bad rows (default 1e4)
)";

inline std::set<std::string> withInputOptions(std::set<std::string> own) {
  own.insert(kInputOptions.begin(), kInputOptions.end());
  return own;
}

inline ReaderOptions readerOptionsFrom(const Args& args) {
  ReaderOptions ro;
  ro.format = args.value("format").value_or("auto");
  if (const auto p = args.value("on-error")) {
    if (*p == "skip") ro.policy = ErrorPolicy::SkipAndCount;
    else if (*p == "stop") ro.policy = ErrorPolicy::StopAtFirst;
    else throw UsageError("--on-error: expected skip or stop, got '" + *p + "'");
  }
  auto positive = [&](const char* name, double fallback) {
    const double v = args.number(name, fallback);
    if (!(v > 0.0)) throw UsageError(std::string("--") + name + ": must be positive");
    return v;
  };
  ro.g_m_s2 = positive("g", ro.g_m_s2);
  ro.rate_range_deg_s = positive("rate-range", ro.rate_range_deg_s);
  ro.accel_range_g = positive("accel-range", ro.accel_range_g);
  ro.nominal_rate_hz = positive("rate-hz", ro.nominal_rate_hz);
  if (const auto s = args.value("accel-sign")) {
    const auto sign = accelSignFromString(*s);
    if (!sign) throw UsageError("--accel-sign: expected default, negated or specific-force, got '" + *s + "'");
    ro.accel_sign = *sign;
  }
  ro.columns = args.value("columns").value_or("");
  ro.time_unit = args.value("time-unit").value_or("");
  ro.gyro_unit = args.value("gyro-unit").value_or("");
  ro.accel_unit = args.value("accel-unit").value_or("");
  if (args.has("sample-rate")) ro.sample_rate_hz = positive("sample-rate", 0.0);
  ro.range.max_rate_rad_s = units::degToRad(positive("max-rate", units::radToDeg(ro.range.max_rate_rad_s)));
  ro.range.max_accel_m_s2 = positive("max-accel", ro.range.max_accel_m_s2);
  if (const auto spec = args.value("axes")) {
    std::string error;
    if (!parseAxesSpec(*spec, error)) throw UsageError(error);  // a usage error, not an unreadable input
    ro.axes = *spec;
  }
  return ro;
}

// Prints the reader's rejected lines/packets and its warnings, each "cmd: file:line: reason": at most
// 10 of each in full, then one line per kind with its count (core/io/input_problem.hpp).
inline void printReaderMessages(std::ostream& err, const std::string& cmd, const SampleReader& r) {
  for (const auto& line : summarise(r.problems())) err << cmd << ": " << line << '\n';
  for (const auto& line : summarise(r.warnings())) err << cmd << ": warning: " << line << '\n';
}

}  // namespace sd::cli
