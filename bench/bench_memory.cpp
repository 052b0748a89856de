// Peak resident memory of the commands that read a whole recording (issue 19: <= 200 MB on a 1 GB
// file), each run as the real `strapdown` binary on a still 207 Hz imu300cc record simulated once in
// the temp directory (increments text, ~157 B a sample; STRAPDOWN_BENCH_MB sets its size, default
// 1000). The figure is the child's ru_maxrss; the time is wall time (the machine is shared). Quote the
// median of the repetitions.

#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace {

const std::string kLla = "40.752169,-89.672332,250";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("strapdown-bench-memory-" + std::to_string(::getpid()) + "-" + name))
      .string();
}

// Runs the CLI with its output to /dev/null; the exit code and the child's peak RSS in MB.
std::pair<int, double> runCli(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {STRAPDOWN_CLI_PATH};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, cargv[0], &actions, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return {-1, 0.0};
  int status = 0;
  rusage usage{};
  if (::wait4(pid, &status, 0, &usage) != pid) return {-1, 0.0};
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, static_cast<double>(usage.ru_maxrss) / 1024.0};
}

struct Recording {
  std::string path;
  double mb = 0.0;
  ~Recording() {
    if (!path.empty()) std::filesystem::remove(path);
  }
};

const Recording& recording() {
  static Recording r = [] {
    Recording g;
    const char* env = std::getenv("STRAPDOWN_BENCH_MB");
    const double mb = env ? std::atof(env) : 1000.0;
    // 157 B a line at 207 Hz: 32.5 kB a second.
    const double seconds = std::max(60.0, std::round(mb * 1e6 / (157.0 * 207.0)));
    g.path = tempPath("rest.txt");
    if (runCli({"simulate", "--scenario", "static", "--duration", std::to_string(seconds), "--output", g.path}).first == 0)
      g.mb = static_cast<double>(std::filesystem::file_size(g.path)) / 1e6;
    return g;
  }();
  return r;
}

// `expected_code`: calibrate on a single pose refuses (exit 1) after it has read everything.
void peakOf(benchmark::State& state, std::vector<std::string> args, int expected_code = 0) {
  const Recording& rec = recording();
  if (rec.mb <= 0.0) return state.SkipWithError("could not simulate the recording");
  for (auto& a : args) {
    if (a == "@IN@") a = rec.path;
    if (a == "@OUT@") a = tempPath("out");
  }
  double peak = 0.0;
  for (auto _ : state) {
    const auto [code, mb] = runCli(args);
    if (code != expected_code) return state.SkipWithError(("exit code " + std::to_string(code)).c_str());
    peak = mb;
  }
  std::filesystem::remove(tempPath("out"));
  state.counters["peak_MB"] = peak;
  state.counters["input_MB"] = rec.mb;
}

void BM_Detect(benchmark::State& s) { peakOf(s, {"detect", "@IN@", "--output", "@OUT@"}); }
void BM_DetectQuietestBlock(benchmark::State& s) {
  peakOf(s, {"detect", "@IN@", "--rest-capture-s", "0.5", "--output", "@OUT@"});  // start too short: 3 passes
}
void BM_AlignWhole(benchmark::State& s) { peakOf(s, {"align", "@IN@", "--init-lla", kLla}); }
void BM_AlignAuto(benchmark::State& s) { peakOf(s, {"align", "@IN@", "--init-lla", kLla, "--auto"}); }
void BM_Allan(benchmark::State& s) { peakOf(s, {"allan", "@IN@", "--output", "@OUT@"}); }
void BM_Calibrate(benchmark::State& s) { peakOf(s, {"calibrate", "@IN@", "--init-lla", kLla}, 1); }
void BM_Convert(benchmark::State& s) { peakOf(s, {"convert", "@IN@", "--output", "@OUT@"}); }
void BM_Process(benchmark::State& s) {
  peakOf(s, {"process", "@IN@", "--format", "increments", "--init-lla", kLla, "--output", "@OUT@"});
}

#define PEAK(fn) BENCHMARK(fn)->Unit(benchmark::kSecond)->Iterations(1)->Repetitions(3)->UseRealTime()
PEAK(BM_Detect);
PEAK(BM_DetectQuietestBlock);
PEAK(BM_AlignWhole);
PEAK(BM_AlignAuto);
PEAK(BM_Allan);
PEAK(BM_Calibrate);
PEAK(BM_Convert);
PEAK(BM_Process);

}  // namespace
BENCHMARK_MAIN();
