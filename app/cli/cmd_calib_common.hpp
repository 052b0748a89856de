#pragma once
// Shared by the calibration subcommands (detect, align, allan, calibrate): reading a whole recording,
// the detector options and "T0:T1" windows. Header only: not a cmd_*.cpp, so it registers nothing.

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/input_options.hpp"
#include "core/calib/stationary_search.hpp"
#include "core/io/reader_factory.hpp"
#include "core/nav/axes_map.hpp"
#include "core/nav/units.hpp"

namespace sd::cli::calib_cli {

// The input options every command that reads a recording shares (app/cli/input_options.hpp).
inline const std::string kReaderOptionsHelp = [] {
  const std::string h = kInputOptionsHelp;
  return h.substr(h.find('\n') + 1);  // without its "input options:" title
}();

inline std::string detectorOptionsHelp(const std::string& window_default, const std::string& multiplier_default) {
  return "  --detector NAME      variance (default), glrt or seed (the 2003 report's 18-sample blocks)\n"
         "  --detector-window N  samples in the sliding window (default " + window_default +
         "; seed: its range + 1 = 18)\n"
         "  --rest T0:T1         rest capture for the thresholds (seconds); default: the quietest 10 s block\n"
         "  --multiplier M       variance: threshold = M x rest variance per axis (default " + multiplier_default +
         ")\n"
         "  --gamma G            glrt threshold (default: chi2(6W-2) 99.9 % quantile / W)\n"
         "  --hold S             minimum hold time in seconds before 'stationary' is declared (default 0)\n";
}

// The help text with its "%s" placeholder replaced by the option block.
inline std::string withOptions(const char* help, const std::string& options) {
  std::string h = help;
  const auto at = h.find("%s");
  if (at != std::string::npos) h.replace(at, 2, options);
  return h;
}

// Reads every sample; returns -1 on success or an exit code after printing the reason.
inline int loadSamples(const std::string& cmd, const Args& args, std::vector<ImuSample>& out, Io io,
                       bool standard_g_unit = false) {
  if (args.positional().size() != 1) throw UsageError("expected exactly one INPUT file");
  const std::string input = args.positional()[0];
  ReaderOptions ro = readerOptionsFrom(args);
  // calibrate's --g is the local gravity it calibrates against; a file's "g" unit stays the standard one.
  if (standard_g_unit) ro.g_m_s2 = units::kStandardGravity_m_s2;
  const std::optional<Eigen::Matrix3d> axes = axesFrom(args);
  std::string error;
  auto reader = openReader(input, ro, error);
  if (!reader) {
    io.err << "strapdown " << cmd << ": " << error << '\n';
    return error.rfind("unknown format", 0) == 0 ? kExitUsage : kExitInput;
  }
  ImuSample s;
  while (reader->next(s)) {
    if (!s.has(sample_flags::kHasRates)) incrementToRate(s);
    s.flags |= sample_flags::kHasRates;
    if (axes) applyAxes(s, *axes);
    out.push_back(s);
  }
  printReaderMessages(io.err, "strapdown " + cmd, *reader);
  if (reader->stoppedOnError()) return kExitInput;
  if (out.empty()) {
    io.err << "strapdown " << cmd << ": " << input << ": no samples\n";
    return kExitInput;
  }
  return -1;
}

// "T0:T1" in seconds, T0 < T1.
inline std::pair<double, double> parseWindow(const std::string& name, const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--" + name + ": expected T0:T1, got '" + text + "'");
  const double t0 = parseNumber(text.substr(0, colon), "--" + name);
  const double t1 = parseNumber(text.substr(colon + 1), "--" + name);
  if (!(t1 > t0)) throw UsageError("--" + name + ": T1 must be after T0, got '" + text + "'");
  return {t0, t1};
}

// Detector options from the command line; thresholds from --rest or the quietest block (10 s).
// Defaults: window `default_window` samples (0: the detector's own), multiplier for 0.1 % per axis
// unless `default_multiplier` > 0.
inline DetectorOptions detectorOptions(const Args& args, const std::vector<ImuSample>& samples,
                                       long default_window = 0, double default_multiplier = 0.0) {
  DetectorOptions o;
  if (const auto d = args.value("detector")) {
    const auto k = detectorKindFromString(*d);
    if (!k) throw UsageError("--detector: expected variance, glrt or seed, got '" + *d + "'");
    o.kind = *k;
  }
  const long w = args.integer("detector-window", default_window > 0 ? default_window
                                                 : o.kind == DetectorKind::Seed ? o.seed_range + 1 : o.window);
  if (w < 2 || w > 100000) throw UsageError("--detector-window: expected 2..100000 samples, got " + std::to_string(w));
  o.window = static_cast<int>(w);
  o.seed_range = static_cast<int>(w) - 1;
  o.multiplier = args.number("multiplier", default_multiplier > 0 ? default_multiplier
                                                                  : varianceMultiplierFor(o.window, 0.001));
  if (!(o.multiplier > 0)) throw UsageError("--multiplier: must be positive");
  o.glrt_gamma = args.number("gamma", glrtGammaFor(o.window, 0.001));
  o.min_hold_s = args.number("hold", 0.0);
  if (o.kind == DetectorKind::Seed) return o;
  if (const auto r = args.value("rest")) {
    const auto [t0, t1] = parseWindow("rest", *r);
    const auto [b, e] = indexRange(samples, t0, t1);
    if (e < b + 2) throw UsageError("--rest: fewer than 2 samples in " + *r);
    return optionsFromRest(std::vector<ImuSample>(samples.begin() + static_cast<std::ptrdiff_t>(b),
                                                  samples.begin() + static_cast<std::ptrdiff_t>(e)),
                           o);
  }
  const double dt = samples.size() > 1 ? (samples.back().time_s - samples.front().time_s) /
                                             static_cast<double>(samples.size() - 1)
                                       : 0.01;
  const auto block = static_cast<std::size_t>(std::max(2.0, std::round(10.0 / std::max(dt, 1e-6))));
  return optionsFromQuietestBlock(samples, o, block);
}

}  // namespace sd::cli::calib_cli
