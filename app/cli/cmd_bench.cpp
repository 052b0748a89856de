// strapdown bench: a quick built-in benchmark on a simulated cart run, CPU time per sample of the
// mechanization alone and of the whole pipeline (unaided and zupt+nhc), medians of several repeats.
// The Google Benchmark targets in bench/ are the reference figures (docs/validation.md); this one is
// for a quick look on the machine at hand, without a build tree.

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <vector>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "core/nav/strapdown.hpp"
#include "core/pipeline/pipeline.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown bench [--seconds S] [--repeats N]

Simulates S seconds of the rectangle cart scenario (IMU300CC errors, 207 Hz), then times, in CPU time
of this process, the strapdown mechanization alone (ns per epoch) and the whole pipeline without aiding
and with zupt+nhc aiding (us per sample). Each figure is the median of N repeats (min and max beside).
The simulation itself is not timed.

options:
  --seconds S          length of the simulated run, 0.1 .. 3600 s (default 60)
  --repeats N          repeats per figure, 1 .. 100 (default 5)

examples:
  strapdown bench
  strapdown bench --seconds 300 --repeats 9

exit codes: 0 done, 2 usage error.
)";

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Stats {
  double median = 0.0, min = 0.0, max = 0.0;
};
Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  const double median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  return {median, v.front(), v.back()};
}

// CPU seconds per sample of `work` (which processes all samples once), over `repeats` runs.
template <class Work>
Stats timePerSample(int repeats, std::size_t samples, Work work) {
  std::vector<double> per;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = cpuSeconds();
    work();
    per.push_back((cpuSeconds() - t0) / static_cast<double>(samples));
  }
  return stats(per);
}

int runBench(const std::vector<std::string>& argv, Io io) {
  const Args args(argv, {"seconds", "repeats"}, {"help"});
  if (args.flag("help")) {
    io.out << kHelp;
    return kExitOk;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  const double seconds = args.number("seconds", 60.0);
  if (!(seconds >= 0.1 && seconds <= 3600.0)) throw UsageError("--seconds must be within 0.1 .. 3600");
  const long repeats = args.integer("repeats", 5);
  if (repeats < 1 || repeats > 100) throw UsageError("--repeats must be within 1 .. 100");

  // The run: rectangle laps enough to cover `seconds` (10 s rest, 58 s a lap, 10 s rest), cut there.
  sim::ScenarioOptions so;
  so.laps = std::max(1, static_cast<int>(std::ceil((seconds - 20.0) / 58.0)));
  std::string error;
  const auto scenario = sim::makeScenario("rectangle", so, error);
  const auto model = sim::imuPreset("imu300cc");
  if (!scenario || !model) {
    io.err << "strapdown bench: " << (error.empty() ? "no imu300cc preset" : error) << '\n';
    return kExitInput;
  }
  sim::Simulator simulator(*scenario, *model, 1);
  const NavState start = simulator.initialTruth().nav;
  std::vector<ImuSample> samples;
  for (sim::SimSample s; simulator.next(s) && s.imu.time_s <= seconds + 1e-9;) samples.push_back(s.imu);
  if (samples.empty()) {
    io.err << "strapdown bench: the simulated run is empty\n";
    return kExitInput;
  }
  const std::size_t n = samples.size();
  const int reps = static_cast<int>(repeats);

  volatile double sink = 0.0;  // keeps the work from being optimised away
  const Stats mech = timePerSample(reps, n, [&] {
    Strapdown engine(StrapdownOptions{}, start);
    for (const auto& s : samples) engine.step(s);
    sink = sink + engine.state().lat_rad;
  });
  auto pipelineWork = [&](AidingMode mode) {
    return [&, mode] {
      PipelineOptions o;
      o.initial = start;
      o.aiding = mode;
      Pipeline p(o);
      for (const auto& s : samples) p.push(s);
      p.finish();
      sink = sink + p.current().nav.lat_rad;
    };
  };
  const Stats none = timePerSample(reps, n, pipelineWork(AidingMode::None));
  const Stats aided = timePerSample(reps, n, pipelineWork(AidingMode::ZuptNhc));

  char buf[512];
  std::snprintf(buf, sizeof buf,
                "simulated      rectangle cart run, imu300cc, 207 Hz: %.1f s = %zu samples\n"
                "timing         CPU time of this process, median of %d repeats (min .. max)\n",
                samples.back().time_s, n, reps);
  io.out << buf;
  auto line = [&](const char* name, const Stats& s, double scale, const char* unit) {
    std::snprintf(buf, sizeof buf, "%-26s %10.3f %s  (%.3f .. %.3f)\n", name, s.median * scale, unit, s.min * scale,
                  s.max * scale);
    io.out << buf;
  };
  line("mechanization", mech, 1e9, "ns/epoch");
  line("pipeline none", none, 1e6, "us/sample");
  line("pipeline zupt+nhc", aided, 1e6, "us/sample");
  std::snprintf(buf, sizeof buf, "real-time factor zupt+nhc  %.0f x a 207 Hz stream\n",
                aided.median > 0.0 ? 1.0 / (aided.median * 207.0) : 0.0);
  io.out << buf;
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("bench", "time the mechanization and the pipeline on a simulated run (CPU time, medians)", runBench);

}  // namespace sd::cli
