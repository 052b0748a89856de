// Nanoseconds per sample of the whole pipeline (zero-velocity detector + mechanization + 15-state filter)
// on a 1-hour 207 Hz imu300cc run held in memory: the figure that decides whether a changed threshold
// can re-run a whole recorded session at once. Also the pure-INS pipeline for comparison.

#include <benchmark/benchmark.h>

#include <vector>

#include "core/pipeline/pipeline.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/scenarios.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"

namespace {

struct Run {
  std::vector<sd::ImuSample> samples;
  sd::NavState start;
};

// One hour of stop-and-go: rectangle laps (about 75 s each) until an hour is filled.
const Run& hourRun() {
  static const Run run = [] {
    Run r;
    std::string error;
    sd::sim::ScenarioOptions so;
    so.laps = 63;  // 58 s each: the hour is filled
    const auto scenario = sd::sim::makeScenario("rectangle", so, error);
    sd::sim::Simulator sim(*scenario, *sd::sim::imuPreset("imu300cc"), 1);
    const sd::sim::Vibration vibration(sd::sim::cartVibration(), 1);
    r.start = sim.initialTruth().nav;
    sd::sim::SimSample s;
    while (sim.next(s) && s.imu.time_s <= 3600.0) {
      vibration.apply(s.imu, s.truth.nav.vel_n_m_s.norm());
      r.samples.push_back(s.imu);
    }
    return r;
  }();
  return run;
}

void runPipeline(benchmark::State& state, sd::AidingMode mode) {
  const Run& run = hourRun();
  sd::PipelineOptions po;
  po.initial = run.start;
  po.aiding = mode;
  std::size_t outputs = 0;
  for (auto _ : state) {
    sd::Pipeline p(po);
    for (const auto& s : run.samples) outputs += p.push(s).size();
    outputs += p.finish().size();
    benchmark::DoNotOptimize(p.current().nav.lat_rad);
  }
  benchmark::DoNotOptimize(outputs);
  state.counters["samples"] = static_cast<double>(run.samples.size());
  state.counters["per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * static_cast<double>(run.samples.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_PipelineZuptHour(benchmark::State& state) { runPipeline(state, sd::AidingMode::Zupt); }
void BM_PipelineZuptNhcHour(benchmark::State& state) { runPipeline(state, sd::AidingMode::ZuptNhc); }
void BM_PipelineInsOnlyHour(benchmark::State& state) { runPipeline(state, sd::AidingMode::None); }

}  // namespace

BENCHMARK(BM_PipelineZuptHour)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);
BENCHMARK(BM_PipelineZuptNhcHour)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true);
BENCHMARK(BM_PipelineInsOnlyHour)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true);

BENCHMARK_MAIN();
