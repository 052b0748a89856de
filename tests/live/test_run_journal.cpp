// The run journal (core/io/run_journal.hpp): entries survive kill -9 of the writer, a cut-off last line
// is skipped and reported, the fold follows add / edit / delete, and `strapdown process RUN` and
// `strapdown export RUN` use what the operator entered (start, calibration, aiding, annotations).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "core/io/run_journal.hpp"
#include "core/pipeline/motion_profile.hpp"
#include "core/io/run_writer.hpp"
#include "core/nav/units.hpp"
#include "tests/cli_test_util.hpp"
#include "tests/run_test_util.hpp"
#include "tests/test_util.hpp"

namespace sd {
namespace {

JournalEntry initialEntry(double lat, double lon, double h, double yaw) {
  JournalEntry e("initial");
  e.number("lat_deg", lat).number("lon_deg", lon).number("height_m", h).vector3("vel_n_m_s", Eigen::Vector3d::Zero());
  e.number("roll_deg", 0.0).number("pitch_deg", 0.0).number("yaw_deg", yaw);
  return e;
}

JournalEntry annotation(const char* kind, int id, double start, double end, const std::string& label) {
  JournalEntry e(kind);
  e.integer("id", id).number("start_s", start).number("end_s", end).text("label", label).text("category", "note");
  return e;
}

// "final        lat 45.000000123 deg  lon ..." and "attitude     roll .. pitch .. yaw Y deg".
struct Summary {
  double lat = NAN, lon = NAN, roll = NAN, pitch = NAN, yaw = NAN;
};
Summary summaryOf(const std::string& out) {
  Summary s;
  std::smatch m;
  if (std::regex_search(out, m, std::regex(R"(final\s+lat ([-0-9.]+) deg\s+lon ([-0-9.]+) deg)"))) {
    s.lat = std::stod(m[1]);
    s.lon = std::stod(m[2]);
  }
  if (std::regex_search(out, m, std::regex(R"(roll ([-0-9.]+)\s+pitch ([-0-9.]+)\s+yaw ([-0-9.]+) deg\n)"))) {
    s.roll = std::stod(m[1]);
    s.pitch = std::stod(m[2]);
    s.yaw = std::stod(m[3]);
  }
  return s;
}

TEST(RunJournal, EveryAcknowledgedEntrySurvivesKillMinus9) {
  const std::string dir = test::scratchPath("journal_kill");
  std::filesystem::create_directories(dir);
  int acks[2];
  ASSERT_EQ(::pipe(acks), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The "window": one entry after another, each acknowledged once append() returned.
    ::close(acks[0]);
    RunJournal j(dir);
    for (int i = 1;; ++i) {
      if (!j.append(annotation("annotation_add", i, i, i, "marker " + std::to_string(i)), i)) ::_exit(3);
      const char c = 'a';
      if (::write(acks[1], &c, 1) != 1) ::_exit(4);
      ::usleep(2000);
    }
  }
  ::close(acks[1]);
  int acknowledged = 0;
  char c;
  while (acknowledged < 25 && ::read(acks[0], &c, 1) == 1) ++acknowledged;
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ::close(acks[0]);
  ASSERT_TRUE(WIFSIGNALED(status));
  SessionJournal j;
  std::string error;
  ASSERT_TRUE(readRunJournal(dir, j, error)) << error;
  // Every acknowledged entry is there; at most the one being written when the signal came is extra.
  EXPECT_GE(j.annotations.size(), 25u);
  for (std::size_t i = 0; i < 25; ++i) EXPECT_EQ(j.annotations[i].label, "marker " + std::to_string(i + 1));
  EXPECT_TRUE(j.problems.empty()) << j.problems.front();
}

TEST(RunJournal, FoldsEditsAndDeletesAndSkipsACutOffLine) {
  const std::string dir = test::scratchPath("journal_fold");
  std::filesystem::create_directories(dir);
  {
    RunJournal j(dir);
    ASSERT_TRUE(j.ok()) << j.error();
    EXPECT_TRUE(j.append(initialEntry(10.0, 20.0, 5.0, 0.0), std::nan("")));
    EXPECT_TRUE(j.append(initialEntry(45.5, 7.25, 300.0, 30.0), 3.0));
    EXPECT_TRUE(j.append(annotation("annotation_add", 1, 4.0, 4.0, "stop"), 4.0));
    EXPECT_TRUE(j.append(annotation("annotation_add", 2, 5.0, 9.0, "push, \"north\""), 9.0));
    EXPECT_TRUE(j.append(annotation("annotation_add", 3, 11.0, 11.0, "oops"), 11.0));
    EXPECT_TRUE(j.append(annotation("annotation_edit", 1, 4.5, 4.5, "stop (edited)"), 12.0));
    JournalEntry del("annotation_delete");
    del.integer("id", 3);
    EXPECT_TRUE(j.append(del, 12.5));
    JournalEntry mode("aiding");
    mode.text("mode", "zupt").integer("residual_window", 41).number("false_alarm", 1e-4);
    EXPECT_TRUE(j.append(mode, 13.0));
    EXPECT_EQ(j.entries(), 8u);
  }
  {
    // A reopened run continues the numbering.
    RunJournal j(dir);
    EXPECT_EQ(j.entries(), 8u);
    JournalEntry cal("calibration_applied");
    cal.vector3("gyro_bias_rad_s", {1e-4, -2e-4, 3e-4}).vector3("accel_bias_m_s2", {0.01, 0.0, -0.02});
    EXPECT_TRUE(j.append(cal, 14.0));
  }
  // A crash in the middle of a line, and a line from nowhere.
  std::ofstream(dir + "/journal.jsonl", std::ios::app) << "{\"seq\": 99, \"kind\": \"bogus\"}\n{\"seq\": 100, \"kind\": \"annot";
  SessionJournal j;
  std::string error;
  ASSERT_TRUE(readRunJournal(dir, j, error)) << error;
  EXPECT_EQ(j.entries, 9u);
  ASSERT_EQ(j.problems.size(), 2u);
  EXPECT_NE(j.problems[0].find("journal.jsonl:10: unknown kind"), std::string::npos) << j.problems[0];
  EXPECT_NE(j.problems[1].find("journal.jsonl:11: cut off"), std::string::npos) << j.problems[1];
  ASSERT_TRUE(j.initial);
  EXPECT_EQ(j.initial->lat_deg, 45.5);  // the last entry of a kind is what is in force
  EXPECT_EQ(j.initial->yaw_deg, 30.0);
  ASSERT_EQ(j.annotations.size(), 2u);
  EXPECT_EQ(j.annotations[0].label, "stop (edited)");
  EXPECT_EQ(j.annotations[0].start_s, 4.5);
  EXPECT_EQ(j.annotations[1].label, "push, \"north\"");
  EXPECT_EQ(j.annotations[1].end_s, 9.0);
  ASSERT_TRUE(j.aiding);
  EXPECT_EQ(j.aiding->mode, AidingMode::Zupt);
  EXPECT_EQ(j.aiding->residual_window, 41);
  ASSERT_TRUE(j.calibration_applied);
  EXPECT_EQ(j.calibration_applied->first.z(), 3e-4);  // shortest round trip: bit-exact
  PipelineOptions o;
  applyJournal(j, o);
  EXPECT_EQ(o.aiding, AidingMode::Zupt);
  EXPECT_EQ(o.residual.false_alarm, 1e-4);
  EXPECT_NEAR(units::radToDeg(o.initial.lat_rad), 45.5, 1e-12);
  EXPECT_EQ(o.accel_bias_m_s2.z(), -0.02);
}

TEST(RunJournal, RecorderAcceptsAFolderHoldingOnlyTheJournal) {
  const std::string dir = test::scratchPath("journal_first");
  std::filesystem::create_directories(dir);
  { RunJournal(dir).append(initialEntry(1.0, 2.0, 3.0, 0.0), std::nan("")); }
  RunWriter w(dir, RunMetadata{});
  EXPECT_TRUE(w.ok()) << w.error();
  EXPECT_TRUE(w.close());
  // ... but never a folder that holds a run already.
  RunWriter again(dir, RunMetadata{});
  EXPECT_FALSE(again.ok());
}

// The operator's session, journaled into a recorded run: process and export follow it.
class JournaledRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::writeSimulatedRun("journal_run");
    RunJournal j(dir_);
    // Entered after Connect: a start far from run.json's (the truth at 40.75 N), then corrected.
    j.append(initialEntry(10.0, 10.0, 0.0, 0.0), std::nan(""));
    j.append(initialEntry(45.5, 7.25, 300.0, 30.0), 2.0);
    j.append(annotation("annotation_add", 1, 11.0, 11.0, "journal marker"), 11.0);
    j.append(annotation("annotation_add", 2, 20.0, 22.0, "journal range"), 22.0);
    j.append(annotation("annotation_add", 3, 23.0, 23.0, "deleted"), 23.0);
    JournalEntry del("annotation_delete");
    del.integer("id", 3);
    j.append(del, 24.0);
  }
  static inline std::string dir_;
};

TEST_F(JournaledRun, ProcessStartsWhereTheOperatorSaid) {
  const auto r = test::runCli({"process", dir_});
  ASSERT_EQ(r.code, 0) << r.err;
  const Summary s = summaryOf(r.out);
  // 29 s unaided with IMU300CC errors drifts about 0.55 km from the start (0.005 deg); the start is
  // the journal's 45.5 N 7.25 E, not run.json's 40.75 N -89.67 E (5 deg and 97 deg away).
  EXPECT_NEAR(s.lat, 45.5, 0.01) << r.out;
  EXPECT_NEAR(s.lon, 7.25, 0.01) << r.out;
  // Identical to giving the same start on the command line.
  const auto explicit_start = test::runCli({"process", dir_, "--init-lla", "45.5,7.25,300", "--init-rpy", "0,0,30"});
  ASSERT_EQ(explicit_start.code, 0) << explicit_start.err;
  EXPECT_EQ(r.out, explicit_start.out);
  // An option given wins over the journal.
  const auto other = test::runCli({"process", dir_, "--init-lla", "40,-89,250"});
  EXPECT_NEAR(summaryOf(other.out).lat, 40.0, 0.01) << other.out;
}

TEST_F(JournaledRun, AJournaledMountIsTheMountTheRunIsProcessedWith) {
  // The window journals its "IMU on the vehicle" fields; process RUN then equals process RUN
  // --mount-rpy with the same angles (the attitude written is the vehicle's: yaw 30 - 5 deg at the start).
  const std::string copy = test::scratchPath("journal_run_mount");
  std::filesystem::copy(dir_, copy, std::filesystem::copy_options::recursive);
  {
    RunJournal j(copy);
    JournalEntry m("mount");
    m.number("roll_deg", 0.0).number("pitch_deg", 2.0).number("yaw_deg", 5.0).flag("estimate", false);
    j.append(m, 3.0);
  }
  const auto journaled = test::runCli({"process", copy, "--output", test::scratchPath("mount_j.csv")});
  const auto given = test::runCli({"process", dir_, "--mount-rpy", "0,2,5", "--output", test::scratchPath("mount_g.csv")});
  const auto none = test::runCli({"process", dir_, "--output", test::scratchPath("mount_n.csv")});
  ASSERT_EQ(journaled.code, 0) << journaled.err;
  ASSERT_EQ(given.code, 0) << given.err;
  EXPECT_EQ(test::readFile(test::scratchPath("mount_j.csv")), test::readFile(test::scratchPath("mount_g.csv")));
  EXPECT_NE(test::readFile(test::scratchPath("mount_j.csv")), test::readFile(test::scratchPath("mount_n.csv")));
  SessionJournal j;
  std::string error;
  ASSERT_TRUE(readRunJournal(copy, j, error)) << error;
  PipelineOptions o;
  applyJournal(j, o);
  EXPECT_NEAR(o.mount.pitch_rad, units::degToRad(2.0), 1e-15);
  EXPECT_NEAR(o.mount.yaw_rad, units::degToRad(5.0), 1e-15);
  EXPECT_FALSE(o.aiding_options.estimate_mount);
}

TEST(RunJournal, AJournaledFootProfileIsTheProfileTheRunIsProcessedWith) {
  const std::string dir = test::scratchPath("journal_foot");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    RunJournal j(dir);
    JournalEntry d("detector");
    d.text("profile", "foot").text("detector", "glrt").integer("window", 17).number("multiplier", 2.45);
    d.flag("thresholds_from_rest", true);
    ASSERT_TRUE(j.append(d, 1.0));
    JournalEntry a("aiding");  // the window's false-alarm field, which for the foot is the GLRT's
    a.text("mode", "zupt").integer("residual_window", 31).number("false_alarm", 1e-5);
    ASSERT_TRUE(j.append(a, 1.0));
  }
  SessionJournal j;
  std::string error;
  ASSERT_TRUE(readRunJournal(dir, j, error)) << error;
  PipelineOptions o, foot;
  applyJournal(j, o);
  applyMotionProfile(MotionProfile::Foot, foot);
  EXPECT_EQ(o.profile_name, "foot");
  EXPECT_EQ(o.detector.window_s, foot.detector.window_s);
  EXPECT_FALSE(o.residual_detector);
  EXPECT_EQ(o.aiding_options.zaru_after_s, foot::kStanding_s);
  EXPECT_EQ(o.detector.false_alarm, 1e-5);
}

TEST_F(JournaledRun, AppliedGyroBiasTurnsTheHeadingByBiasTimesDuration) {
  // A copy of the run with a journaled z gyro bias of 0.01 deg/s: subtracting it for the 29 s turns
  // the unaided heading against the same run without it by -b T cos(roll) / cos(pitch) (the Euler
  // rate of a body z rate; the errors are the same in both runs and cancel in the difference). The
  // unaided tilt grows from 0 to ~12 / -15 deg over the run, so the factor goes from 1 to 1.013.
  const std::string copy = test::scratchPath("journal_run_bias");
  std::filesystem::copy(dir_, copy, std::filesystem::copy_options::recursive);
  const double b_deg_s = 0.01;
  {
    RunJournal j(copy);
    JournalEntry cal("calibration_applied");
    cal.vector3("gyro_bias_rad_s", {0.0, 0.0, units::degToRad(b_deg_s)}).vector3("accel_bias_m_s2", Eigen::Vector3d::Zero());
    j.append(cal, 5.0);
  }
  const auto base = test::runCli({"process", dir_});
  const auto biased = test::runCli({"process", copy});
  ASSERT_EQ(biased.code, 0) << biased.err;
  const double duration_s = 29.0;
  double dyaw = summaryOf(biased.out).yaw - summaryOf(base.out).yaw;
  if (dyaw > 180.0) dyaw -= 360.0;
  if (dyaw < -180.0) dyaw += 360.0;
  const Summary f = summaryOf(base.out);
  const double tilt = std::cos(units::degToRad(f.roll)) / std::cos(units::degToRad(f.pitch));
  // Between the untilted and the final-tilt factor, plus 1e-3 deg for the two printed yaws (3 decimals).
  EXPECT_LE(dyaw, -b_deg_s * duration_s * std::min(1.0, tilt) + 1e-3) << base.out << biased.out;
  EXPECT_GE(dyaw, -b_deg_s * duration_s * std::max(1.0, tilt) - 1e-3) << base.out << biased.out;
}

TEST_F(JournaledRun, ExportCarriesTheJournalsStartAnnotationsAndKml) {
  const std::string csv = test::scratchPath("journal_run.csv"), kml = test::scratchPath("journal_run.kml"),
                    json = test::scratchPath("journal_run.json");
  const auto r = test::runCli({"export", dir_, "--csv", csv, "--kml", kml, "--json", json});
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string header = test::readFile(csv);
  EXPECT_NE(header.find("initial.lat_deg,lon_deg,height_m = 45.5, 7.25, 300"), std::string::npos);
  EXPECT_NE(header.find("yaw convention: heading from north"), std::string::npos);
  EXPECT_NE(header.find("journal%20marker"), std::string::npos);  // in the event column
  EXPECT_EQ(header.find("deleted"), std::string::npos);
  const std::string k = test::readFile(kml);
  EXPECT_NE(k.find("journal marker"), std::string::npos);
  EXPECT_NE(k.find("journal range"), std::string::npos);
  EXPECT_EQ(k.find("<name>deleted"), std::string::npos);
  // KML writes lon,lat,height: the track is at 7.25 E 45.5 N, not 0 N 0 E or run.json's 40.75 N.
  EXPECT_NE(k.find("7.25"), std::string::npos);
  EXPECT_EQ(k.find("-89.67"), std::string::npos);
  JsonValue meta;
  std::string error;
  ASSERT_TRUE(parseJson(test::readFile(json), meta, error)) << error;
  EXPECT_EQ(meta.find("initial")->numberOr("lat_deg", 0.0), 45.5);
  EXPECT_EQ(meta.find("journal")->numberOr("entries", 0.0), 6.0);
  // The recorder's annotations (3, run.json) and the journal's (2 left after the delete).
  EXPECT_EQ(meta.find("annotations")->items.size(), 5u);
}

}  // namespace
}  // namespace sd
