#pragma once
// The run folder's journal (docs/run-format.md "journal.jsonl"): everything the operator does during
// a session, one JSON object a line, appended as it happens. A line is written with one write(2) on an
// O_APPEND descriptor and fdatasync'd before append() returns, so kill -9 (or a power cut after
// append() returned) loses no entry; a line cut off by a crash mid-write is the last one and has no
// '\n': the reader skips it and says so.
//
// Every line carries "seq" (1, 2, ...), "utc" (wall clock when it took effect), "device_time_s" (the
// newest sample's device time then; null before the first sample) and "kind"; the rest depends on the
// kind (see the table in docs/run-format.md). The window re-runs the whole session whenever a setting
// changes, so what the window shows is the run processed with the LAST value of each kind:
// readRunJournal() gives that state, applyJournal() puts it into PipelineOptions.
//
// No Qt: the CLI (process, export), the window and the tests share it.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/io/export_run.hpp"
#include "core/pipeline/pipeline.hpp"

namespace sd {

namespace run_files {
inline constexpr const char* kJournal = "journal.jsonl";
}

// One entry under construction: its kind and fields in order. Units in every key name.
class JournalEntry {
 public:
  explicit JournalEntry(std::string kind) : kind_(std::move(kind)) {}
  JournalEntry& number(const std::string& key, double v);  // non-finite -> null
  JournalEntry& integer(const std::string& key, std::int64_t v);
  JournalEntry& text(const std::string& key, const std::string& v);
  JournalEntry& flag(const std::string& key, bool v);
  JournalEntry& vector3(const std::string& key, const Eigen::Vector3d& v);
  const std::string& kind() const { return kind_; }
  const std::string& fields() const { return fields_; }  // `, "key": value` pairs

 private:
  std::string kind_, fields_;
};

class RunJournal {
 public:
  // Opens (creating when absent) `dir`/journal.jsonl for appending; `dir` must exist. An existing
  // journal (a reopened run) is continued: seq goes on from its last line.
  explicit RunJournal(const std::string& dir);
  ~RunJournal();
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;

  bool ok() const { return fd_ >= 0 && error_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& path() const { return path_; }
  std::uint64_t entries() const { return seq_; }

  // Writes the line and syncs it to the disk. False (error() says why) when it could not.
  bool append(const JournalEntry& e, double device_time_s);

 private:
  std::string path_, error_;
  int fd_ = -1;
  std::uint64_t seq_ = 0;
};

struct JournalAnnotation {
  std::uint64_t id = 0;  // stable across edits; the window's annotation id
  double start_s = 0.0, end_s = 0.0;  // device time; end == start for a marker
  std::string label, category;
};

struct JournalCapture {  // a bias window captured in the Calibrate dock
  double t0_s = 0.0, t1_s = 0.0;
  std::uint64_t samples = 0;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
};

struct JournalInitial {
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  std::array<double, 3> vel_n_m_s{0.0, 0.0, 0.0};
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;
  bool level_from_rest = false;  // roll and pitch levelled from the still start (then not the above)
};

struct JournalDetector {
  std::string profile = "cart";  // the motion profile (motion_profile.hpp); the foot's sets the detector
  DetectorKind kind = DetectorKind::Variance;
  int window = 17;
  double multiplier = 2.45;
  bool thresholds_from_rest = true;
  Eigen::Vector3d gyro_var_rad2_s2 = Eigen::Vector3d::Zero();  // the fixed thresholds (from_rest false)
  Eigen::Vector3d accel_var_m2_s4 = Eigen::Vector3d::Zero();
};

struct JournalAiding {
  AidingMode mode = AidingMode::None;
  int residual_window = 31;
  double false_alarm = 1e-3;
};

// The journal folded: the last value of each kind, the annotations after every add, edit and delete.
struct SessionJournal {
  bool present = false;  // the run has a journal file
  std::uint64_t entries = 0;
  std::optional<JournalInitial> initial;
  std::optional<JournalAiding> aiding;
  std::optional<JournalDetector> detector;
  // Applied calibration; zero biases mean "cleared".
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> calibration_applied;  // gyro rad/s, accel m/s^2
  std::vector<JournalCapture> captures;  // every capture, in order
  // The sensor-to-body axes the source applied before recording (so the recorded samples are in body
  // axes already): reported, never applied again.
  std::optional<std::string> axes;
  // The IMU's attitude on the vehicle (PipelineOptions::mount), and whether the filter estimated it.
  std::optional<std::array<double, 3>> mount_rpy_deg;
  bool estimate_mount = false;
  std::vector<JournalAnnotation> annotations;  // in the order they were added
  std::vector<std::string> problems;           // "journal.jsonl:LINE: reason" for each skipped line
};

// Reads and folds `dir`/journal.jsonl. An absent journal gives an empty state (present false) and true;
// false only when it exists and cannot be read (`error` set). Bad lines are skipped into `problems`.
bool readRunJournal(const std::string& dir, SessionJournal& out, std::string& error);

// Puts the folded initial state, mount, calibration, aiding and detector settings into `o` (what is
// absent is left as it is).
void applyJournal(const SessionJournal& j, PipelineOptions& o);

// A run folder as the window left it: run.json (`meta`) with the journal folded in (`journal`). In
// `meta` the journal's initial state replaces run.json's "initial", its annotations follow the
// recorder's, and the members "calibration" (applied biases and every capture), "thresholds" (the
// detector settings), "aiding" and "journal" (entries, skipped lines) say what was in force at the end,
// so an export's header, JSON and report carry them. False with `error` when either cannot be read.
bool readRunSession(const std::string& dir, RunJsonContent& meta, SessionJournal& journal, std::string& error);

std::string aidingModeName(AidingMode m);  // none, zupt, zupt+nhc
std::optional<AidingMode> aidingModeFromName(const std::string& name);

}  // namespace sd
