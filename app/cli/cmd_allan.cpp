// strapdown allan: overlapping Allan deviation per axis with the fitted noise terms.

#include <cmath>
#include <cstdio>
#include <ostream>

#include "app/cli/cmd_calib_common.hpp"
#include "app/cli/output_check.hpp"
#include "core/calib/allan_stream.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown allan INPUT [--output allan.csv] [options]

Overlapping Allan deviation of the six axes of a rest recording (IEEE Std 952), and the fitted
noise terms of sigma^2 = 3Q^2/tau^2 + N^2/tau + (2 ln2/pi) B^2 + K^2 tau/3 + R^2 tau^2/2, printed in
continuous-density units next to per-sample units:
  N  angle / velocity random walk: deg/sqrt(h) (= 60 x deg/sqrt(s)) and per-sample sigma N/sqrt(dt)
  B  bias instability: from the fit, and min(sigma)/0.664 (IEEE convention; raw minimum = 0.664 x it)
  K  rate random walk: deg/h/sqrt(h) and the per-sample bias step K sqrt(dt)
N is read on the -1/2 slope region when there is one (else from the fit); each term's tau range is
printed. Refuses fewer than 10,000 samples; warns under 10 minutes (use 2-3 h of rest for B and K).
Uneven time stamps (more than 1 % of intervals over 5 % off the median) are resampled onto a uniform
grid with a message, or refused with --uneven refuse.
--output writes tau_s,m,terms,adev_gyro_[xyz]_rad_s,adev_accel_[xyz]_m_s2.

options:
%s  --output FILE             Allan deviation CSV
  --points-per-decade N     tau points per decade (default 10)
  --max-tau-fraction F      longest tau as a fraction of the record (default 0.25)
  --terms LIST              terms the fit may use, e.g. N,K (default Q,N,B,K,R)
  --uneven resample|refuse  what to do with uneven time stamps (default resample)

examples:
  strapdown allan rest_3h.txt --output allan.csv
  strapdown allan rest_3h.txt --terms N,B,K

exit codes: 0 done, 1 unreadable input, a record too short or an unwritable output, 2 usage error.
)";

unsigned parseTerms(const std::string& text) {
  unsigned mask = 0;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto comma = text.find(',', start);
    const std::string t = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (t == "Q") mask |= kAllanQ;
    else if (t == "N") mask |= kAllanN;
    else if (t == "B") mask |= kAllanB;
    else if (t == "K") mask |= kAllanK;
    else if (t == "R") mask |= kAllanR;
    else throw UsageError("--terms: expected a list of Q, N, B, K, R, got '" + t + "'");
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return mask;
}

int runAllan(const std::vector<std::string>& argv, Io io) {
  const Args args(argv, withInputOptions({"format", "on-error", "output", "points-per-decade", "max-tau-fraction", "terms", "uneven"}), {"help"});
  if (args.flag("help")) {
    io.out << calib_cli::withOptions(kHelp, calib_cli::kReaderOptionsHelp);
    return kExitOk;
  }
  AllanOptions o;
  const long ppd = args.integer("points-per-decade", 10);
  if (ppd < 1 || ppd > 100) throw UsageError("--points-per-decade: expected 1..100, got " + std::to_string(ppd));
  o.points_per_decade = static_cast<int>(ppd);
  o.max_tau_fraction = args.number("max-tau-fraction", 0.25);
  if (!(o.max_tau_fraction > 0 && o.max_tau_fraction <= 0.5))
    throw UsageError("--max-tau-fraction: expected (0, 0.5]");
  if (const auto t = args.value("terms")) o.fit_terms = parseTerms(*t);
  if (const auto u = args.value("uneven")) {
    if (*u != "resample" && *u != "refuse") throw UsageError("--uneven: expected resample or refuse, got '" + *u + "'");
    o.resample_uneven = *u == "resample";
  }

  if (const int rc = refuseUnsafeOutputs("allan", args.positional(), fileOutputs(args, {"output"}), io); rc >= 0)
    return rc;
  // Two passes (allan_stream.hpp): the first is the recording's own, which reports what the reader
  // found; nothing it computed counts when that pass failed.
  calib_cli::RecordingFile rec;
  int rc = -1;
  bool first = true;
  const SamplePasses passes = [&](const SampleVisit& visit) {
    if (!first) {
      if (rc < 0) rec.passes()(visit);  // nothing to compute after a failed first pass
      return;
    }
    first = false;
    rc = rec.firstPass("allan", args, io, [&](const ImuSample& s) { visit(s); });
  };
  std::string error;
  const auto r = allanDeviation(passes, o, error);
  if (rc >= 0) return rc;
  if (rec.failed(io)) return kExitInput;
  if (!r) {
    io.err << "strapdown allan: " << rec.input() << ": " << error << '\n';
    return kExitInput;
  }
  if (!r->warning.empty()) io.err << "strapdown allan: warning: " << r->warning << '\n';
  if (!r->note.empty()) io.err << "strapdown allan: " << rec.input() << ": " << r->note << '\n';
  if (const auto path = args.value("output")) {
    OutputFile out(*path, true);
    std::FILE* f = out.get();
    bool good = out.ok() && out.check(std::fputs("tau_s,m,terms,adev_gyro_x_rad_s,adev_gyro_y_rad_s,adev_gyro_z_rad_s,"
                                                 "adev_accel_x_m_s2,adev_accel_y_m_s2,adev_accel_z_m_s2\n", f) >= 0);
    for (std::size_t k = 0; good && k < r->points.size(); ++k) {
      const auto& p = r->points[k];
      good = out.check(std::fprintf(f, "%.9g,%zu,%zu", p.tau_s, p.m, p.terms) >= 0);
      for (int i = 0; good && i < 6; ++i) good = out.check(std::fprintf(f, ",%.9g", p.adev(i)) >= 0);
      good = good && out.check(std::fputc('\n', f) != EOF);
    }
    if (!good || !out.commit()) {
      io.err << "strapdown allan: " << out.error() << '\n';
      return kExitInput;
    }
  }
  char buf[512];
  std::snprintf(buf, sizeof buf, "samples      %zu over %.1f s (dt %.6g s), %zu tau points\n", r->samples,
                r->duration_s, r->sample_interval_s, r->points.size());
  io.out << buf;
  const double dt = r->sample_interval_s;
  const double d = units::kDegPerRad;
  io.out << "gyro   N [deg/sqrt(h)]  per-sample [deg/s]  B fit [deg/h]  B min/0.664 [deg/h] (tau s)  "
            "K [deg/h/sqrt(h)]  K step [deg/s/sample]\n";
  for (int i = 0; i < 3; ++i) {
    const auto& f = r->fit[static_cast<std::size_t>(i)];
    std::snprintf(buf, sizeof buf, "  %c    %-17.4g %-19.4g %-14.4g %-12.4g (%-9.4g)    %-18.4g %.4g\n", "xyz"[i],
                  f.N * d * 60.0, f.N / std::sqrt(dt) * d, f.B * d * 3600.0, f.B_min * d * 3600.0, f.tau_at_min_s,
                  f.K * d * 3600.0 * 60.0, f.K * std::sqrt(dt) * d);
    io.out << buf;
  }
  io.out << "accel  N [m/s/sqrt(h)]  per-sample [m/s^2]  B fit [mg]     B min/0.664 [mg] (tau s)     "
            "K [m/s^2/sqrt(h)]  K step [m/s^2/sample]\n";
  for (int i = 3; i < 6; ++i) {
    const auto& f = r->fit[static_cast<std::size_t>(i)];
    const double mg = 1e3 / units::kStandardGravity_m_s2;
    std::snprintf(buf, sizeof buf, "  %c    %-17.4g %-19.4g %-14.4g %-12.4g (%-9.4g)    %-18.4g %.4g\n",
                  "xyz"[i - 3], f.N * 60.0, f.N / std::sqrt(dt), f.B * mg, f.B_min * mg, f.tau_at_min_s, f.K * 60.0,
                  f.K * std::sqrt(dt));
    io.out << buf;
  }
  // Where each figure came from: a term is read where it is the largest part of the fit.
  io.out << "tau ranges   N: its -1/2 slope region (or where it dominates the fit); B, K: where each dominates\n";
  for (int i = 0; i < 6; ++i) {
    const auto& f = r->fit[static_cast<std::size_t>(i)];
    std::string line = std::string("  ") + (i < 3 ? "gyro " : "accel") + " " + "xyz"[i % 3];
    auto range = [&](const char* name, double lo, double hi, const char* how) {
      if (!(hi > 0)) return;
      std::snprintf(buf, sizeof buf, "  %s %.4g-%.4g s%s", name, lo, hi, how);
      line += buf;
    };
    range("N", f.n_tau_lo_s, f.n_tau_hi_s, f.n_from_slope ? " (slope -1/2)" : " (fit)");
    range("B", f.dominant_lo_s[2], f.dominant_hi_s[2], "");
    range("K", f.dominant_lo_s[3], f.dominant_hi_s[3], "");
    if (f.n_from_slope && f.N_fit > 0) {
      std::snprintf(buf, sizeof buf, "  (fit N %+.1f %%)", 100.0 * (f.N_fit / f.N - 1.0));
      line += buf;
    }
    io.out << line << '\n';
  }
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("allan", "overlapping Allan deviation per axis with fitted N, B, K", runAllan);

}  // namespace sd::cli
