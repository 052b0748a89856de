// Issue 20 item 6: a z-up unit read through the axes map, and a unit mounted at 2 deg pitch and 5 deg
// yaw on the vehicle (told with the mount, or estimating it), navigate as well as an aligned unit:
// ZUPT+NHC on the rectangle (5 laps, 150 m), the same 20 seeds. "As well" is judged against the
// aligned case's own Monte-Carlo spread: the medians of two 20-seed samples of one distribution differ
// by sqrt(2) x 1.2533 sd / sqrt(20) (standard error of a median, normal approximation), and 3 of those
// is the tolerance. Every figure is printed for the CI log (docs/validation.md quotes them).

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/calib/chi_square.hpp"
#include "core/nav/units.hpp"
#include "tests/aiding/zupt_harness.hpp"

using namespace sd;

namespace {
constexpr int kSeeds = 20;

struct Spread {
  std::vector<double> final_m, vertical_m, yaw_err_deg;
  std::vector<MountEstimate> mounts;
  Eigen::Matrix3d accel_misalignment = Eigen::Matrix3d::Zero();
  double path_m = 0.0;
  double median() const { return test::median(final_m); }
  double sd() const {
    const double mean = std::accumulate(final_m.begin(), final_m.end(), 0.0) / static_cast<double>(final_m.size());
    double v = 0.0;
    for (double x : final_m) v += (x - mean) * (x - mean);
    return std::sqrt(v / static_cast<double>(final_m.size() - 1));
  }
  double worst() const { return *std::max_element(final_m.begin(), final_m.end()); }
};

Spread runSeeds(test::ZuptConfig c) {
  Spread s;
  c.scenario = "rectangle";
  c.aiding = AidingMode::ZuptNhc;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    c.seed = static_cast<std::uint64_t>(seed);
    const test::ZuptRun r = test::runZupt(c);
    s.final_m.push_back(r.final_horizontal_m);
    s.vertical_m.push_back(r.max_vertical_m);
    s.yaw_err_deg.push_back(std::abs(r.final_yaw_error_deg));
    s.mounts.push_back(r.mount);
    s.accel_misalignment = r.accel_misalignment;
    s.path_m = r.path_length_m;
  }
  return s;
}

void print(const char* name, const Spread& s) {
  std::printf("%-34s final median %.3f m (%.2f %%), worst %.3f m, sd %.3f m; max vertical median %.3f m; "
              "final |yaw error| median %.2f deg\n",
              name, s.median(), 100 * s.median() / s.path_m, s.worst(), s.sd(), test::median(s.vertical_m),
              test::median(s.yaw_err_deg));
}

const Spread& aligned() {
  static const Spread s = runSeeds({});
  return s;
}

// 3 standard errors of the difference of two 20-seed medians, from the aligned case's spread.
double medianTolerance() { return 3.0 * std::sqrt(2.0) * 1.2533 * aligned().sd() / std::sqrt(double(kSeeds)); }

void expectAsAccurateAsAligned(const Spread& s) {
  EXPECT_LE(std::abs(s.median() - aligned().median()), medianTolerance());
  // The worst seed may not be worse than the aligned worst by more than the aligned sd (the spread
  // of a 20-seed maximum is of that order).
  EXPECT_LE(s.worst(), aligned().worst() + aligned().sd());
}

const EulerAngles kMount{0.0, units::degToRad(2.0), units::degToRad(5.0)};
}  // namespace

TEST(MountProof, AlignedReference) {
  print("aligned", aligned());
  std::printf("tolerance on the median: %.3f m\n", medianTolerance());
  EXPECT_LE(aligned().median() / aligned().path_m, 0.02);  // the rectangle's own target
}

TEST(MountProof, ZUpSensorThroughTheAxesMap) {
  test::ZuptConfig c;
  c.sim_C_s_b = sim::zUpSensorFromBody();
  c.axes_C_b_s = sim::zUpSensorFromBody().transpose();  // --axes x,-y,-z
  const Spread s = runSeeds(c);
  print("z-up sensor, --axes x,-y,-z", s);
  expectAsAccurateAsAligned(s);
}

TEST(MountProof, MountedUnitWithItsMount) {
  test::ZuptConfig c;
  c.sim_mount = kMount;
  c.mount = kMount;  // --mount-rpy 0,2,5
  const Spread s = runSeeds(c);
  print("mounted 0,2,5, --mount-rpy 0,2,5", s);
  expectAsAccurateAsAligned(s);
}

TEST(MountProof, MountedUnitIgnoredIsWorse) {
  // What the mount is for: told nothing, the NHC holds the IMU's own lateral and vertical velocity to
  // zero, and the 2 deg pitch and 5 deg yaw offsets become a climb and a sideways slip on every leg.
  test::ZuptConfig c;
  c.sim_mount = kMount;
  const Spread s = runSeeds(c);
  print("mounted 0,2,5, no mount given", s);
  EXPECT_GT(test::median(s.vertical_m), 2.0 * test::median(aligned().vertical_m));
}

TEST(MountProof, MountedUnitEstimatingItsMount) {
  test::ZuptConfig c;
  c.sim_mount = kMount;
  c.estimate_mount = true;  // --mount-rpy auto
  const Spread s = runSeeds(c);
  print("mounted 0,2,5, --mount-rpy auto", s);
  expectAsAccurateAsAligned(s);
  // What the NHC sees is the direction the accelerometers integrate the motion along: an accelerometer
  // x axis leaning by M_zx towards z (M the triad's cross-coupling, f_meas = (I + M) f) adds M_zx V to
  // the vertical velocity of every leg, exactly as a pitch offset would, and M_yx V to the lateral one
  // as a yaw offset of -M_yx. The estimate is consistent with that axis; the physical mount differs
  // from it by the triad's misalignment (imu300cc preset: M_zx -0.005, M_yx 0.004 rad).
  const double pitch_axis = kMount.pitch_rad + s.accel_misalignment(2, 0);
  const double yaw_axis = kMount.yaw_rad - s.accel_misalignment(1, 0);
  std::vector<double> pitch_err, yaw_err, pitch_sigma, yaw_sigma, nees, pitch_mount_err, yaw_mount_err;
  for (const auto& m : s.mounts) {
    ASSERT_TRUE(m.estimated);
    pitch_err.push_back(units::radToDeg(m.rpy.pitch_rad - pitch_axis));
    yaw_err.push_back(units::radToDeg(m.rpy.yaw_rad - yaw_axis));
    pitch_mount_err.push_back(units::radToDeg(m.rpy.pitch_rad - kMount.pitch_rad));
    yaw_mount_err.push_back(units::radToDeg(m.rpy.yaw_rad - kMount.yaw_rad));
    pitch_sigma.push_back(units::radToDeg(m.sigma_pitch_rad));
    yaw_sigma.push_back(units::radToDeg(m.sigma_yaw_rad));
    nees.push_back(std::pow(pitch_err.back() / pitch_sigma.back(), 2) + std::pow(yaw_err.back() / yaw_sigma.back(), 2));
    std::printf("  seed %zu: against the accelerometer axis pitch %+.3f (1-sigma %.3f) yaw %+.3f (%.3f) deg; against "
                "the mount %+.3f, %+.3f deg\n",
                nees.size(), pitch_err.back(), pitch_sigma.back(), yaw_err.back(), yaw_sigma.back(),
                pitch_mount_err.back(), yaw_mount_err.back());
  }
  auto absMax = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  const double mean_nees = std::accumulate(nees.begin(), nees.end(), 0.0) / static_cast<double>(nees.size());
  std::printf("mount estimate over %d seeds, against the accelerometer axis: pitch error max %.3f deg (1-sigma median "
              "%.3f), yaw error max %.3f deg (1-sigma median %.3f), mean NEES %.2f (2 dof); against the mount: pitch "
              "max %.3f, yaw max %.3f deg\n",
              kSeeds, absMax(pitch_err), test::median(pitch_sigma), absMax(yaw_err), test::median(yaw_sigma), mean_nees,
              absMax(pitch_mount_err), absMax(yaw_mount_err));
  // The 20-seed mean NEES of a consistent 2-dof estimate lies in chi2inv(0.005/0.995, 40)/20 = 1.03-3.33
  // (99 %); over-confidence is the failure that matters.
  EXPECT_LE(mean_nees, chiSquareQuantile(0.995, 2.0 * kSeeds) / kSeeds);
  // Against the physical mount the error is the triad's misalignment plus the estimate's own: within
  // |M| + 3.5 sigma for every seed (a 1 % chance over 20 seeds for a consistent estimate).
  EXPECT_LT(absMax(pitch_mount_err), units::radToDeg(std::abs(s.accel_misalignment(2, 0))) +
                                         3.5 * *std::max_element(pitch_sigma.begin(), pitch_sigma.end()));
  EXPECT_LT(absMax(yaw_mount_err), units::radToDeg(std::abs(s.accel_misalignment(1, 0))) +
                                       3.5 * *std::max_element(yaw_sigma.begin(), yaw_sigma.end()));
}
