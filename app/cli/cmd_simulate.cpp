// strapdown simulate: a scenario through an IMU error model -> a samples file (any writer format) and
// its truth CSV.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/output_check.hpp"
#include "core/io/nav_csv_writer.hpp"
#include "core/io/sample_writer.hpp"
#include "core/nav/units.hpp"
#include "core/sim/presets.hpp"
#include "core/sim/simulate.hpp"
#include "core/sim/vibration.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown simulate --scenario NAME --output FILE [options]

Simulates an IMU on a test cart with exact increments from an analytic trajectory on the rotating
WGS-84 earth, adds the errors of an IMU model, and writes the samples and (optionally) their truth.

options:
  --scenario NAME      static, seed_push, yaw360, pitch360, rectangle, mixed, robot, multi_position
                       (required; see docs/simulator.md)
  --imu PRESET         ideal, imu300cc (default), adis16488
  --rate HZ            sample rate (default 207)
  --seed N             random seed, a whole number >= 0 (default 1); the same seed gives the same bits
  --format FMT         samples file format: %FORMATS% (default increments)
  --output FILE        samples file (required)
  --truth FILE         truth CSV, one row at t = 0 and one per sample:
                       time_s,lat_deg,lon_deg,height_m,vel_n_m_s,vel_e_m_s,vel_d_m_s,roll_deg,pitch_deg,
                       yaw_deg,stationary
  --init-lla LAT,LON,H start position, degrees, degrees, metres (default 40.752169,-89.672332,250)
  --lat DEG --lon DEG --height M   the same, one at a time (not together with --init-lla)
  --yaw DEG            initial heading (default 0: north)
  --laps N             rectangle only: number of laps (default 5, 58 s each)
  --duration S         static only: length of the rest (default 60)
  --gravity MODEL      gravity the specific force is built with: wgs84 (default) or seed
  --vibration KIND     none (default) or cart: the rolling cart's wheel vibration while it moves
                       (0.5 m/s^2 and 2 deg/s RMS per m/s, 14-37 Hz; bounded motion the truth omits)
  --mount-rpy R,P,Y    the IMU's roll, pitch, yaw on the vehicle, degrees (default 0,0,0); the truth
                       stays the vehicle's (process with the same --mount-rpy, or auto)
  --sensor-frame F     frd (default) or z-up: the unit reports x forward, y left, z up (a level unit
                       reads +1 g on z; process with --axes x,-y,-z)

examples:
  strapdown simulate --scenario seed_push --imu ideal --output push.txt --truth push_truth.csv
  strapdown simulate --scenario rectangle --laps 2 --imu imu300cc --seed 7 --rate 207 \
      --format increments --output rect.txt --truth rect_truth.csv --init-lla 45.0,7.6,300
  strapdown process push.txt --format increments --init-lla 40.752169,-89.672332,250 --output sol.csv

exit codes: 0 done, 1 unwritable output, 2 usage error (unknown scenario, preset or format).
)";

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string helpText() {
  std::string h = kHelp;
  const std::string key = "%FORMATS%";
  h.replace(h.find(key), key.size(), joined(writerFormatNames()));
  return h;
}

sim::ScenarioOptions scenarioOptions(const Args& args, const std::string& scenario) {
  sim::ScenarioOptions o;
  const bool single = args.has("lat") || args.has("lon") || args.has("height");
  if (args.has("init-lla") && single)
    throw UsageError("give either --init-lla or --lat/--lon/--height, not both");
  double lat = units::radToDeg(o.origin.lat_rad), lon = units::radToDeg(o.origin.lon_rad),
         h = o.origin.height_m;
  if (args.has("init-lla")) {
    const auto lla = args.numberList("init-lla", 3);
    lat = lla[0];
    lon = lla[1];
    h = lla[2];
  }
  lat = args.number("lat", lat);
  lon = args.number("lon", lon);
  h = args.number("height", h);
  if (!(std::abs(lat) < 89.0))
    throw UsageError("latitude must be within (-89, 89) deg, got " + std::to_string(lat));
  if (!(std::abs(h) <= 10000.0)) throw UsageError("height must be within +-10000 m");
  o.origin = {units::degToRad(lat), units::degToRad(lon), h};
  o.initial_yaw_rad = units::degToRad(args.number("yaw", 0.0));
  if (args.has("laps") && scenario != "rectangle")
    throw UsageError("--laps applies only to --scenario rectangle");
  if (args.has("duration") && scenario != "static")
    throw UsageError("--duration applies only to --scenario static");
  const long laps = args.integer("laps", o.laps);
  if (laps < 1 || laps > 1000) throw UsageError("--laps: expected 1 to 1000, got " + std::to_string(laps));
  o.laps = static_cast<int>(laps);
  o.duration_s = args.number("duration", o.duration_s);
  if (!(o.duration_s >= 1.0 && o.duration_s <= 86400.0))
    throw UsageError("--duration: expected 1 to 86400 s");
  return o;
}

void printSummary(std::ostream& os, const sim::Scenario& s, const std::string& imu, std::uint64_t seed,
                  const sim::Simulator& sim, double rate_hz, const NavState& start) {
  const EulerAngles e = eulerFromDcm(start.C_n_b);
  const auto& err = sim.errors();
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "scenario     %s: %s\n"
                "samples      %llu at %.6g Hz over %.3f s\n"
                "imu          %s, seed %llu\n"
                "turn-on bias gyro %.4f %.4f %.4f deg/s, accel %.3f %.3f %.3f mg\n"
                "start        --init-lla %.9f,%.9f,%.3f --init-rpy %.6f,%.6f,%.6f\n",
                s.name.c_str(), s.description.c_str(), static_cast<unsigned long long>(sim.sampleCount()),
                rate_hz, s.trajectory->duration_s(), imu.c_str(), static_cast<unsigned long long>(seed),
                units::radToDeg(err.gyroTurnOn_rad_s().x()), units::radToDeg(err.gyroTurnOn_rad_s().y()),
                units::radToDeg(err.gyroTurnOn_rad_s().z()), 1e3 * units::ms2ToG(err.accelTurnOn_m_s2().x()),
                1e3 * units::ms2ToG(err.accelTurnOn_m_s2().y()),
                1e3 * units::ms2ToG(err.accelTurnOn_m_s2().z()), units::radToDeg(start.lat_rad),
                units::radToDeg(start.lon_rad), start.height_m, units::radToDeg(e.roll_rad),
                units::radToDeg(e.pitch_rad), units::radToDeg(e.yaw_rad));
  os << buf;
}

int runSimulate(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  {"scenario", "imu", "rate", "seed", "format", "output", "truth", "init-lla", "lat", "lon",
                   "height", "yaw", "laps", "duration", "gravity", "vibration", "mount-rpy", "sensor-frame"},
                  {"help"});
  if (args.flag("help")) {
    io.out << helpText();
    return kExitOk;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  const std::string scenario_name = args.required("scenario");
  const std::string output = args.required("output");

  std::string error;
  const sim::ScenarioOptions so = scenarioOptions(args, scenario_name);
  const auto scenario = sim::makeScenario(scenario_name, so, error);
  if (!scenario)
    throw UsageError("--scenario: " + error + " (expected one of " + joined(sim::scenarioNames()) + ")");

  const std::string imu_name = args.value("imu").value_or("imu300cc");
  const auto imu = sim::imuPreset(imu_name);
  if (!imu)
    throw UsageError("--imu: expected one of " + joined(sim::imuPresetNames()) + ", got '" + imu_name + "'");

  sim::SimOptions options;
  options.rate_hz = args.number("rate", 207.0);
  if (!(options.rate_hz >= 1.0 && options.rate_hz <= 100000.0))
    throw UsageError("--rate: expected 1 to 100000 Hz");
  const long seed = args.integer("seed", 1);
  if (seed < 0) throw UsageError("--seed: expected a whole number >= 0, got " + std::to_string(seed));
  if (const auto g = args.value("gravity")) {
    const auto m = gravityModelFromString(*g);
    if (!m) throw UsageError("--gravity: expected wgs84 or seed, got '" + *g + "'");
    options.gravity = *m;
  }

  if (args.has("mount-rpy")) {
    const auto m = args.numberList("mount-rpy", 3);
    for (double a : m) {
      if (!(std::abs(a) <= 360.0)) throw UsageError("--mount-rpy: angles must be degrees within [-360, 360]");
    }
    options.mount = {units::degToRad(m[0]), units::degToRad(m[1]), units::degToRad(m[2])};
  }
  const std::string sensor_frame = args.value("sensor-frame").value_or("frd");
  if (sensor_frame == "z-up") options.C_s_b = sim::zUpSensorFromBody();
  else if (sensor_frame != "frd") throw UsageError("--sensor-frame: expected frd or z-up, got '" + sensor_frame + "'");

  sim::VibrationOptions vib;
  if (const auto v = args.value("vibration")) {
    if (*v == "cart") vib = sim::cartVibration();
    else if (*v != "none") throw UsageError("--vibration: expected none or cart, got '" + *v + "'");
  }
  const sim::Vibration vibration(vib, static_cast<std::uint64_t>(seed));

  WriterOptions wo;
  wo.format = args.value("format").value_or("increments");
  const auto formats = writerFormatNames();
  if (std::find(formats.begin(), formats.end(), wo.format) == formats.end()) {
    throw UsageError("--format: expected one of " + joined(formats) + ", got '" + wo.format + "'");
  }

  sim::Simulator simulator(*scenario, *imu, static_cast<std::uint64_t>(seed), options);
  const sim::TruthSample start = simulator.initialTruth();
  const EulerAngles e0 = eulerFromDcm(start.nav.C_n_b);
  char line[256];
  wo.header_comments.push_back("strapdown simulate: scenario " + scenario->name + ", imu " + imu_name +
                               ", seed " + std::to_string(seed));
  std::snprintf(line, sizeof line,
                "rate %.6g Hz; start lat %.9f deg, lon %.9f deg, h %.3f m, rpy %.6f %.6f %.6f deg",
                options.rate_hz, units::radToDeg(start.nav.lat_rad), units::radToDeg(start.nav.lon_rad),
                start.nav.height_m, units::radToDeg(e0.roll_rad), units::radToDeg(e0.pitch_rad),
                units::radToDeg(e0.yaw_rad));
  wo.header_comments.emplace_back(line);
  if (args.has("mount-rpy") || sensor_frame != "frd") {
    std::snprintf(line, sizeof line, "imu mounted at rpy %.6g %.6g %.6g deg on the vehicle, sensor frame %s",
                  units::radToDeg(options.mount.roll_rad), units::radToDeg(options.mount.pitch_rad),
                  units::radToDeg(options.mount.yaw_rad), sensor_frame.c_str());
    wo.header_comments.emplace_back(line);
  }

  if (const int rc = refuseUnsafeOutputs("simulate", {}, fileOutputs(args, {"output", "truth"}), io); rc >= 0)
    return rc;
  auto writer = openWriter(output, wo, error);
  if (!writer) {
    io.err << "strapdown simulate: " << error << '\n';
    return kExitInput;
  }
  std::unique_ptr<NavCsvWriter> truth;
  if (const auto t = args.value("truth")) {
    truth = std::make_unique<NavCsvWriter>(*t, std::vector<std::string>{"stationary"});
    if (!truth->ok()) {
      io.err << "strapdown simulate: " << truth->error() << '\n';
      return kExitInput;
    }
    truth->write(start.nav, {start.stationary ? 1.0 : 0.0});
  }

  sim::SimSample x;
  while (simulator.next(x)) {
    vibration.apply(x.imu, x.truth.nav.vel_n_m_s.norm());
    if (!writer->write(x.imu)) break;
    if (truth) truth->write(x.truth.nav, {x.truth.stationary ? 1.0 : 0.0});
  }
  const bool samples_ok = writer->close();
  if (!samples_ok) {
    io.err << "strapdown simulate: " << writer->error() << '\n';
    return kExitInput;
  }
  if (truth && !truth->close()) {
    io.err << "strapdown simulate: " << truth->error() << '\n';
    return kExitInput;
  }
  printSummary(io.out, *scenario, imu_name, static_cast<std::uint64_t>(seed), simulator, options.rate_hz,
               start.nav);
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("simulate", "simulate an IMU on a test-cart scenario and write samples with their truth",
                  runSimulate);

}  // namespace sd::cli
