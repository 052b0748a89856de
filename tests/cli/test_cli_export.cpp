#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

#include "app/cli/commands.hpp"
#include "core/io/export_run.hpp"
#include "core/io/reader_factory.hpp"
#include "core/io/run_writer.hpp"
#include "tests/test_util.hpp"

using namespace sd;

namespace {
struct Result {
  int code;
  std::string out, err;
};
Result runCli(std::vector<std::string> argv) {
  std::ostringstream out, err;
  const int code = cli::run(argv, {out, err});
  return {code, out.str(), err.str()};
}

constexpr double kDt = 0.005;  // 200 Hz
constexpr int kSamples = 400;

ImuSample sampleAt(int k) {
  ImuSample s;
  s.time_s = 10.0 + k * kDt;  // device time does not start at zero
  s.dt_s = kDt;
  // A level unit at rest with small, distinct values on every axis so a column swap would show.
  s.gyro_rad_s = {1e-4 * std::sin(0.1 * k), -2e-4 * std::cos(0.07 * k), 3e-5 * k / kSamples};
  s.accel_m_s2 = {0.01 * std::sin(0.05 * k), -0.02 * std::cos(0.03 * k), -9.80 + 1e-3 * std::sin(0.2 * k)};
  s.dtheta_rad = s.gyro_rad_s * kDt;
  s.dvel_m_s = s.accel_m_s2 * kDt;
  s.temperature_c = 25.0 + 0.001 * k;
  s.flags = sample_flags::kHasRates;
  return s;
}
double hostTimeAt(int k) { return 0.25 + k * kDt + 1e-4 * (k % 7); }  // arrival jitter

// A two-second run with two annotations; one label holds a comma (which must not split the row).
std::string writeRun(const std::string& name) {
  const std::string dir = test::scratchPath(name);
  RunMetadata meta;
  meta.source = "test";
  meta.device_port = "/dev/ttyUSB0";
  meta.init_lat_deg = 40.75;
  meta.init_lon_deg = -89.67;
  meta.init_height_m = 250.0;
  meta.init_yaw_deg = 90.0;
  meta.sections = {{"calibration", "{\"gyro_bias_rad_s\": [1e-5, 2e-5, 3e-5]}"}, {"thresholds", "{\"gyro_rad_s\": 0.01}"}};
  meta.annotations = {{10.5012, "push starts"}, {11.2, "stop, then go"}};
  RunWriter w(dir, meta);
  EXPECT_TRUE(w.ok()) << w.error();
  for (int k = 1; k <= kSamples; ++k) w.writeSample(sampleAt(k), hostTimeAt(k));
  EXPECT_TRUE(w.close()) << w.error();
  return dir;
}

struct Csv {
  std::vector<std::string> comments, header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
};
Csv parseCsv(const std::string& path) {
  Csv csv;
  std::istringstream in(test::readFile(path));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  };
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) csv.comments.push_back(line.substr(2));
    else if (csv.header.empty()) csv.header = split(line);
    else csv.rows.push_back(split(line));
  }
  return csv;
}
double d(const std::string& s) { return std::stod(s); }
}  // namespace

TEST(CliExport, RoundTripThroughTheGenericCsvReader) {
  const std::string run = writeRun("export_run_a");
  const std::string out = test::scratchPath("export_a.csv");
  const std::string json = test::scratchPath("export_a.json");
  const auto r = runCli({"export", run, "--csv", out, "--json", json});
  ASSERT_EQ(r.code, 0) << r.err;

  // The generic reader takes the exported file as an IMU file: the raw rates and specific force come
  // back bit-identical (shortest round-trip decimals), at the original device timestamps.
  ReaderOptions ro;
  ro.format = "csv";
  std::string error;
  auto reader = openReader(out, ro, error);
  ASSERT_TRUE(reader) << error;
  ImuSample s;
  int k = 0;
  while (reader->next(s)) {
    ++k;
    const ImuSample want = sampleAt(k);
    ASSERT_EQ(s.time_s, want.time_s) << "row " << k;
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(s.gyro_rad_s[a], want.gyro_rad_s[a]) << "row " << k << " axis " << a;
      EXPECT_EQ(s.accel_m_s2[a], want.accel_m_s2[a]) << "row " << k << " axis " << a;
    }
  }
  EXPECT_EQ(k, kSamples);
  EXPECT_EQ(reader->problems().count(), 0u);

  const Csv csv = parseCsv(out);
  ASSERT_EQ(csv.rows.size(), static_cast<std::size_t>(kSamples));
  const int host = csv.col("host_time_s"), time = csv.col("time_s"), event = csv.col("event");
  const int lat = csv.col("lat_deg"), yaw = csv.col("yaw_deg"), stat = csv.col("stationary_flag");
  ASSERT_GE(host, 0);
  ASSERT_GE(event, 0);
  ASSERT_GE(lat, 0);
  ASSERT_GE(stat, 0);
  EXPECT_EQ(csv.col("sigma_n_m"), -1) << "1-sigma columns only when aided";
  std::map<std::string, int> labelled;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const auto& row = csv.rows[i];
    ASSERT_EQ(row.size(), csv.header.size()) << "row " << i;
    const int kk = static_cast<int>(i) + 1;
    EXPECT_EQ(d(row[static_cast<std::size_t>(host)]), hostTimeAt(kk));
    EXPECT_EQ(d(row[static_cast<std::size_t>(time)]), sampleAt(kk).time_s);
    const std::string& ev = row[static_cast<std::size_t>(event)];
    if (!ev.empty()) labelled[decodeEventLabel(ev)] = kk;
    EXPECT_EQ(ev.find_first_of(" ,;"), std::string::npos) << "an event field must not split: " << ev;
    EXPECT_TRUE(row[static_cast<std::size_t>(stat)] == "0" || row[static_cast<std::size_t>(stat)] == "1");
    // At rest for 2 s the unaided solution stays within metres of the start (tilt error from the
    // 0.02 m/s^2 accelerations: 0.5 * 0.02 * 2^2 = 0.04 m, i.e. < 1e-6 deg), yaw stays near 90 deg.
    EXPECT_NEAR(d(row[static_cast<std::size_t>(lat)]), 40.75, 1e-6);
    EXPECT_NEAR(d(row[static_cast<std::size_t>(yaw)]), 90.0, 0.1);
  }
  // Markers go to the nearest sample: 10.5012 s -> k = 100 (10.5 s); 11.2 s -> k = 240. Labels come
  // back whole (blanks and the comma were percent-encoded so the row keeps its column count).
  ASSERT_EQ(labelled.size(), 2u);
  EXPECT_EQ(labelled["push starts"], 100);
  EXPECT_EQ(labelled["stop, then go"], 240);

  // The header carries the metadata: version, device, calibration, thresholds, initial attitude.
  const std::string header = [&] {
    std::string all;
    for (const auto& c : csv.comments) all += c + "\n";
    return all;
  }();
  EXPECT_NE(header.find(std::string("software version ") + STRAPDOWN_VERSION), std::string::npos) << header;
  EXPECT_NE(header.find("run.device.port = /dev/ttyUSB0"), std::string::npos) << header;
  EXPECT_NE(header.find("run.calibration.gyro_bias_rad_s = [1e-05,2e-05,3e-05]"), std::string::npos) << header;
  EXPECT_NE(header.find("run.thresholds.gyro_rad_s = 0.01"), std::string::npos) << header;
  EXPECT_NE(header.find("initial.roll_deg,pitch_deg,yaw_deg = 0, 0, 90"), std::string::npos) << header;
  EXPECT_NE(header.find("annotation = 11.2 s: stop, then go"), std::string::npos) << header;

  // --json is the run's metadata as the run keeps it, annotations included.
  const std::string meta = test::readFile(json);
  EXPECT_EQ(meta, test::readFile(run + "/run.json"));
  EXPECT_NE(meta.find("\"text\": \"stop, then go\""), std::string::npos);
}

TEST(CliExport, SolutionMatchesProcessToItsPrintedPrecision) {
  // Same samples as a run and as an increments file: export (from the run) and process (from the
  // file) must give the same solution; process prints lat/lon with 12 decimals, height with 6.
  const std::string run = writeRun("export_run_b");
  std::string text = "# time_s dtheta_x dtheta_y dtheta_z dvel_x dvel_y dvel_z\n";
  // The run's increments are written losslessly, so rebuild them from the same function.
  for (int k = 1; k <= kSamples; ++k) {
    const ImuSample s = sampleAt(k);
    char line[256];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", s.time_s, s.dtheta_rad.x(),
                  s.dtheta_rad.y(), s.dtheta_rad.z(), s.dvel_m_s.x(), s.dvel_m_s.y(), s.dvel_m_s.z());
    text += line;
  }
  const std::string input = test::writeFile("export_b.txt", text);
  const std::string proc = test::scratchPath("export_b_process.csv");
  const std::string out = test::scratchPath("export_b.csv");
  ASSERT_EQ(runCli({"process", input, "--format", "increments", "--init-lla", "40.75,-89.67,250", "--init-rpy", "0,0,90",
                    "--output", proc})
                .code,
            0);
  const auto r = runCli({"export", run, "--csv", out, "--columns", "time_s,lat_deg,lon_deg,height_m,vel_n_m_s,event"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv a = parseCsv(out), p = parseCsv(proc);
  ASSERT_EQ(a.header, (std::vector<std::string>{"time_s", "lat_deg", "lon_deg", "height_m", "vel_n_m_s", "event"}));
  ASSERT_EQ(p.rows.size(), a.rows.size() + 1);  // process adds the initial state as its first row
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const auto& e = a.rows[i];
    const auto& q = p.rows[i + 1];
    EXPECT_NEAR(d(e[0]), d(q[0]), 1e-9);
    EXPECT_NEAR(d(e[1]), d(q[1]), 1e-12);
    EXPECT_NEAR(d(e[2]), d(q[2]), 1e-12);
    EXPECT_NEAR(d(e[3]), d(q[3]), 1e-6);
    EXPECT_NEAR(d(e[4]), d(q[4]), 1e-9);
  }
}

TEST(CliExport, AFileWithoutAStartAttitudeIsLevelledAsProcessLevelsIt) {
  // Issue 20: without --init-rpy a file's roll and pitch come from its start rest, in export as in
  // process, so both give the same solution (before: export started level and a 10 deg tilt put
  // gravity into the horizontal channels). 8 s at rest, rolled 10 deg.
  const double roll = 10.0 * M_PI / 180.0, g = 9.80;
  std::string text = "# time_s dtheta_x dtheta_y dtheta_z dvel_x dvel_y dvel_z\n";
  for (int k = 1; k <= 1600; ++k) {
    const double n = 1e-3 * std::sin(0.37 * k);  // a little deterministic noise for the rest's figures
    char line[256];
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", 10.0 + k * kDt, 1e-6 * n, -1e-6 * n,
                  0.0, n * kDt, -g * std::sin(roll) * kDt, -g * std::cos(roll) * kDt);
    text += line;
  }
  const std::string input = test::writeFile("export_tilted.txt", text);
  const std::string proc = test::scratchPath("export_tilted_process.csv"), out = test::scratchPath("export_tilted.csv");
  const auto p = runCli({"process", input, "--format", "increments", "--init-lla", "40.75,-89.67,250", "--output", proc});
  ASSERT_EQ(p.code, 0) << p.err;
  const auto r = runCli({"export", input, "--format", "increments", "--init-lla", "40.75,-89.67,250", "--csv", out,
                         "--columns", "time_s,lat_deg,lon_deg,height_m,roll_deg"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(test::readFile(out).find("initial.roll_deg,pitch_deg = levelled from the start rest"), std::string::npos);
  const Csv a = parseCsv(out), q = parseCsv(proc);
  ASSERT_EQ(q.rows.size(), a.rows.size() + 1);
  for (std::size_t i = 0; i < a.rows.size(); i += 97) {
    EXPECT_NEAR(d(a.rows[i][1]), d(q.rows[i + 1][1]), 1e-12) << i;
    EXPECT_NEAR(d(a.rows[i][3]), d(q.rows[i + 1][3]), 1e-6) << i;
  }
  // Levelled: the roll is the tilt (to the noise), and the unit stays put (mm over 8 s, not the
  // 0.5 g x t^2 / 2 = 50 m a level start would give).
  EXPECT_NEAR(d(a.rows.back()[4]), 10.0, 0.05);
  EXPECT_NEAR(d(a.rows.back()[1]), 40.75, 1e-6);
}

TEST(CliExport, TimeRangeAndAidedColumns) {
  const std::string run = writeRun("export_run_c");
  const std::string out = test::scratchPath("export_c.csv");
  const auto r = runCli({"export", run, "--csv", out, "--from", "10.5", "--to", "11.0", "--aiding", "zupt",
                         "--rest-capture-s", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv csv = parseCsv(out);
  // Samples at 10 + k/200 s with k in [100, 200]: 101 rows, first and last at the range ends.
  ASSERT_EQ(csv.rows.size(), 101u);
  const int time = csv.col("time_s"), sig = csv.col("sigma_n_m");
  ASSERT_GE(sig, 0);
  EXPECT_EQ(d(csv.rows.front()[static_cast<std::size_t>(time)]), sampleAt(100).time_s);
  EXPECT_EQ(d(csv.rows.back()[static_cast<std::size_t>(time)]), sampleAt(200).time_s);
  // Aided at rest the filter's position 1-sigma is finite and positive.
  const double sigma = d(csv.rows.back()[static_cast<std::size_t>(sig)]);
  EXPECT_TRUE(std::isfinite(sigma) && sigma > 0.0) << sigma;
}

TEST(CliExport, EventsForMarkersAndRanges) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.4};
  // Marker 0.14 is nearer 0.1 than 0.2; markers outside the data go to the first or last sample; the
  // range [0.15, 0.3] covers 0.2 and 0.3 (inclusive ends); two labels on one sample are joined.
  const auto ev = assignEvents(t, {{0.14, 0.14, "a"}, {-5.0, -5.0, "early"}, {0.15, 0.3, "r"}, {9.0, 9.0, "late"},
                                   {0.3, 0.3, "x y"}});
  EXPECT_EQ(ev, (std::vector<std::string>{"early", "a", "r", "r%3B%20x%20y", "late"}));
  EXPECT_EQ(decodeEventLabel(ev[3]), "r; x y");
  EXPECT_EQ(decodeEventLabel("100%25%2"), "100%%2");  // a cut-off escape stays as it is
}

TEST(CliExport, BadInputsAreNamed) {
  const std::string out = test::scratchPath("export_bad.csv");
  const std::string missing = test::scratchPath("no_such_run");
  auto r = runCli({"export", missing, "--csv", out, "--init-lla", "0,0,0"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing + ": no such run folder or file"), std::string::npos) << r.err;
  r = runCli({"export", missing, "--csv", out});  // the missing file is named before anything else
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;

  const std::string run = writeRun("export_run_d");
  r = runCli({"export", run, "--csv", out, "--from", "abc"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--from"), std::string::npos) << r.err;
  r = runCli({"export", run, "--csv", out, "--from", "12", "--to", "11"});
  EXPECT_EQ(r.code, 2);
  r = runCli({"export", run, "--csv", out, "--from", "100", "--to", "200"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no samples with time_s in [100, 200]"), std::string::npos) << r.err;
  r = runCli({"export", run, "--csv", out, "--columns", "time_s,speed_kmh"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("speed_kmh"), std::string::npos) << r.err;

  // A run whose run.json is broken: the message names the file and the byte offset.
  test::writeFile("export_run_d/run.json", "{\"initial\": {\"lat_deg\": 1,, }");
  r = runCli({"export", run, "--csv", out});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(run + "/run.json: byte"), std::string::npos) << r.err;

  const std::string file = test::writeFile("export_bad.txt", "0.005 0 0 0 0 0 -0.049\n");
  r = runCli({"export", file, "--format", "increments", "--csv", out});
  EXPECT_EQ(r.code, 2) << "a file has no start position";
  EXPECT_NE(r.err.find("--init-lla"), std::string::npos) << r.err;
}
