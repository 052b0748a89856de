#pragma once
// Shared by the calibration subcommands (detect, align, allan, calibrate): reading a recording in
// passes, the detector options and "T0:T1" windows. Header only: not a cmd_*.cpp, so it registers nothing.

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/input_options.hpp"
#include "core/calib/sample_passes.hpp"
#include "core/calib/stationary_search.hpp"
#include "core/io/input_spool.hpp"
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

// A recording read in passes (core/calib/sample_passes.hpp) instead of held: the first pass reads the
// whole file and reports what the reader found; later passes re-open it. Memory: one sample.
class RecordingFile {
 public:
  // Opens INPUT (the one positional argument) and reads it through, calling `visit` (if set) on every
  // sample; -1 on success, else an exit code after printing the reason (reader problems and warnings,
  // a stop on error, no samples). calibrate reads a file's "g" unit as the standard one
  // (standard_g_unit): its --g is the local gravity it calibrates against.
  int firstPass(const std::string& cmd, const Args& args, Io io, const std::function<void(const ImuSample&)>& visit = {},
                bool standard_g_unit = false) {
    if (args.positional().size() != 1) throw UsageError("expected exactly one INPUT file");
    cmd_ = cmd;
    input_ = args.positional()[0];
    options_ = readerOptionsFrom(args);
    if (standard_g_unit) options_.g_m_s2 = units::kStandardGravity_m_s2;
    std::string error;
    // A pipe can be read once: it is copied to an unlinked temporary file (as openReader would) that
    // every pass reads, under the input's name.
    if (!spoolInput(input_, spool_, error)) {
      io.err << "strapdown " << cmd << ": " << error << '\n';
      return kExitInput;
    }
    auto reader = open(error);
    if (!reader) {
      io.err << "strapdown " << cmd << ": " << error << '\n';
      return error.rfind("unknown format", 0) == 0 ? kExitUsage : kExitInput;
    }
    ImuSample s;
    while (reader->next(s)) {
      prepare(s);
      if (count_ == 0) first_start_s_ = s.time_s - s.dt_s, first_time_s_ = s.time_s;
      last_time_s_ = s.time_s;
      ++count_;
      if (visit) visit(s);
    }
    printReaderMessages(io.err, "strapdown " + cmd, *reader);
    if (reader->stoppedOnError()) return kExitInput;
    if (count_ == 0) {
      io.err << "strapdown " << cmd << ": " << input_ << ": no samples\n";
      return kExitInput;
    }
    return -1;
  }

  // Later passes: the same samples again, as the calib helpers take them.
  SamplePasses passes() {
    return [this](const SampleVisit& visit) {
      std::string error;
      auto reader = open(error);
      if (!reader) {
        failed_ = true;
        return;
      }
      ImuSample s;
      std::size_t n = 0;
      while (reader->next(s)) {
        prepare(s);
        ++n;
        if (!visit(s)) return;
      }
      if (n != count_) failed_ = true;  // the file changed under us
    };
  }
  // A later pass could not re-open the file or read a different number of samples; prints why.
  bool failed(Io io) const {
    if (failed_)
      io.err << "strapdown " << cmd_ << ": " << input_ << ": changed or unreadable while being read again\n";
    return failed_;
  }

  const std::string& input() const { return input_; }
  std::size_t count() const { return count_; }
  double firstStart() const { return first_start_s_; }  // front().time_s - front().dt_s
  double firstTime() const { return first_time_s_; }
  double lastTime() const { return last_time_s_; }
  // (back().time_s - front().time_s) / (n - 1), 0.01 for one sample: what the defaults are scaled by.
  double meanInterval() const {
    return count_ > 1 ? (last_time_s_ - first_time_s_) / static_cast<double>(count_ - 1) : 0.01;
  }

 private:
  std::unique_ptr<SampleReader> open(std::string& error) const {
    if (!spool_.spooled()) return openReader(input_, options_, error);
    auto reader = openReader(spool_.read_path, options_, error);
    for (auto at = error.find(spool_.read_path); at != std::string::npos;
         at = error.find(spool_.read_path, at + input_.size()))
      error.replace(at, spool_.read_path.size(), input_);
    if (reader) reader->adoptSpool(spool_.keep_alive, input_);
    return reader;
  }
  void prepare(ImuSample& s) const {
    if (!s.has(sample_flags::kHasRates)) incrementToRate(s);
    s.flags |= sample_flags::kHasRates;
  }

  std::string cmd_, input_;
  ReaderOptions options_;
  InputSpool spool_;
  std::size_t count_ = 0;
  double first_start_s_ = 0.0, first_time_s_ = 0.0, last_time_s_ = 0.0;
  bool failed_ = false;
};

// indexRange over a file read once: the samples whose intervals lie inside [t0_s, t1_s] (time order).
class TimeWindow {
 public:
  TimeWindow(double t0_s, double t1_s) : t0_s_(t0_s), t1_s_(t1_s) {}
  // True for the samples inside; after the first sample past t1_s, false for good (done()).
  bool add(const ImuSample& s) {
    if (done_) return false;
    if (!inside_) {
      if (s.time_s - s.dt_s < t0_s_ - 1e-9) return ++k_, false;
      inside_ = true;
      begin_ = k_;
    }
    if (!(s.time_s <= t1_s_ + 1e-9)) return done_ = true, false;
    ++k_;
    return true;
  }
  bool done() const { return done_; }
  std::size_t begin() const { return inside_ ? begin_ : k_; }
  std::size_t end() const { return k_; }

 private:
  double t0_s_, t1_s_;
  bool inside_ = false, done_ = false;
  std::size_t k_ = 0, begin_ = 0;
};

// The quietest 10 s block (optionsFromQuietestBlock) found on the first pass: its block length is 10 s
// at the whole file's mean interval, known only at the end, so the search runs at the length the first
// 4096 samples give and another pass is made only when the whole file says otherwise.
class QuietestBlockPass {
 public:
  void add(const ImuSample& s) {
    if (search_) return search_->add(s);
    head_.push_back(s);
    if (head_.size() < kHead) return;
    const double dt = (head_.back().time_s - head_.front().time_s) / static_cast<double>(head_.size() - 1);
    search_.emplace(blockFor(dt));
    for (const auto& h : head_) search_->add(h);
    head_ = {};
  }
  // Thresholds from the quietest block of the whole file (`rec` after its first pass).
  DetectorOptions options(RecordingFile& rec, const DetectorOptions& base) {
    const std::size_t block = blockFor(rec.meanInterval());
    if (!search_) {  // the whole file is in head_
      search_.emplace(block);
      for (const auto& h : head_) search_->add(h);
      const auto& all = head_;
      return optionsFromQuietestBlock(passesOver(all), base, *search_);
    }
    if (search_->blockSamples() != block) return optionsFromQuietestBlock(rec.passes(), base, block);
    return optionsFromQuietestBlock(rec.passes(), base, *search_);
  }
  static std::size_t blockFor(double dt_s) {
    return static_cast<std::size_t>(std::max(2.0, std::round(10.0 / std::max(dt_s, 1e-6))));
  }

 private:
  static constexpr std::size_t kHead = 4096;
  std::vector<ImuSample> head_;
  std::optional<QuietestBlockSearch> search_;
};

// "T0:T1" in seconds, T0 < T1.
inline std::pair<double, double> parseWindow(const std::string& name, const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw UsageError("--" + name + ": expected T0:T1, got '" + text + "'");
  const double t0 = parseNumber(text.substr(0, colon), "--" + name);
  const double t1 = parseNumber(text.substr(colon + 1), "--" + name);
  if (!(t1 > t0)) throw UsageError("--" + name + ": T1 must be after T0, got '" + text + "'");
  return {t0, t1};
}

// Detector options from the command line; thresholds from --rest or the quietest block (10 s), the
// latter found by `quiet` on the first pass. Defaults: window `default_window` samples (0: the
// detector's own), multiplier for 0.1 % per axis unless `default_multiplier` > 0.
inline DetectorOptions detectorOptions(const Args& args, RecordingFile& rec, QuietestBlockPass& quiet,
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
    std::vector<ImuSample> rest;
    TimeWindow window(t0, t1);
    rec.passes()([&](const ImuSample& s) {
      if (window.add(s)) rest.push_back(s);
      return !window.done();
    });
    if (rest.size() < 2) throw UsageError("--rest: fewer than 2 samples in " + *r);
    return optionsFromRest(rest, o);
  }
  return quiet.options(rec, o);
}

}  // namespace sd::cli::calib_cli
