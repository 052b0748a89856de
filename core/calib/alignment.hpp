#pragma once
// Initial alignment on a stationary window: levelling from the mean specific force and analytic
// gyrocompassing from the mean angular rate (earth rate), with a feasibility verdict. The attitude is
// always built from Euler angles, so C_n_b is orthonormal whatever the data (the seed's Norm(Cbn) =
// 141.89 came from using raw, non-orthogonal measurement vectors as matrix columns).

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/calib/axis_stats.hpp"
#include "core/calib/bias_capture.hpp"
#include "core/calib/stationary_detector.hpp"
#include "core/calib/stationary_search.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/rotation.hpp"

namespace sd {

struct AlignmentOptions {
  double lat_rad = 0.0;
  double height_m = 0.0;
  double user_yaw_rad = 0.0;             // kept when gyrocompassing is refused or not requested
  bool gyrocompass = true;
  double max_heading_sigma_rad = 1.0 * 3.14159265358979323846 / 180.0;  // refuse above this
  double gyro_bias_sigma_rad_s = 0.0;    // a priori bias uncertainty (data sheet), added to the noise
};

struct AlignmentResult {
  EulerAngles euler;                   // roll, pitch from levelling; yaw from earth rate or the user
  Eigen::Matrix3d C_n_b = Eigen::Matrix3d::Identity();
  bool level_ok = false;               // |mean f| close to gravity
  bool gyrocompass_feasible = false;
  bool gyrocompass_used = false;
  std::string verdict;                 // one line: what was done and why
  double heading_sigma_rad = 0.0;      // predicted 1-sigma heading error of the gyrocompass
  double tilt_sigma_rad = 0.0;         // predicted 1-sigma levelling error from accel noise
  double earth_rate_horizontal_rad_s = 0.0;  // Omega cos(lat)
  double measured_rate_norm_rad_s = 0.0;     // |mean omega|
  double t0_s = 0.0, t1_s = 0.0;
  std::size_t samples = 0;
  Eigen::Vector3d mean_gyro_rad_s = Eigen::Vector3d::Zero();   // sum dtheta / sum dt
  Eigen::Vector3d mean_accel_m_s2 = Eigen::Vector3d::Zero();   // sum dvel / sum dt
  Eigen::Vector3d gyro_std_error_rad_s = Eigen::Vector3d::Zero();  // batch means (30 blocks)
  Eigen::Vector3d accel_std_error_m_s2 = Eigen::Vector3d::Zero();
  double gravity_m_s2 = 0.0;  // normal gravity at the site (WGS-84)
};

// Roll and pitch of a level-frame FRD body from the mean specific force f_b = C_b_n (0, 0, -g):
// roll = atan2(-f_y, -f_z), pitch = atan2(f_x, sqrt(f_y^2 + f_z^2)).
EulerAngles levelFromSpecificForce(const Eigen::Vector3d& f_b_m_s2);
// Heading from the mean angular rate after levelling: w_h = C(roll, pitch, 0) w_b = Rz(-yaw) w_ie_n, so
// yaw = atan2(-w_h.y, w_h.x) (Titterton & Weston 2004, Sec. 10.2, analytic coarse alignment).
double headingFromEarthRate(const Eigen::Vector3d& w_b_rad_s, double roll_rad, double pitch_rad);

// Aligns on samples [begin, end).
AlignmentResult alignWindow(std::span<const ImuSample> samples, std::size_t begin, std::size_t end,
                            const AlignmentOptions& options);

// alignWindow one sample at a time, for a window of `n` samples known in advance (a file read twice:
// once to find the window, once to feed it). Holds sums only; alignWindow is this on a span.
class AlignmentAccumulator {
 public:
  explicit AlignmentAccumulator(std::size_t n);
  void add(const ImuSample& s);
  AlignmentResult result(const AlignmentOptions& options) const;
  // The window's per-sample statistics (captureWindow's), with g for the sensor units.
  BiasCaptureResult capture(double g_m_s2) const;

 private:
  std::size_t n_;
  Eigen::Vector3d sum_dtheta_ = Eigen::Vector3d::Zero(), sum_dvel_ = Eigen::Vector3d::Zero();
  double sum_dt_ = 0.0;
  RunningStats<6> stats_;
  BatchMeanAccumulator batch_;
  double t0_s_ = 0.0, t1_s_ = 0.0;
};

struct AutoWindowOptions {
  double min_duration_s = 60.0;  // after merging and trimming
  double margin_s = 1.0;         // trimmed at each end (the detector's window reaches past a motion)
  double max_gap_s = 10.0;       // gaps joined by mergeSegments
  double max_gap_rotation_rad = 0.02 * 3.14159265358979323846 / 180.0;
};

// Automatic: the stationary segment (detector, merged, trimmed) with the smallest predicted heading
// sigma; nullopt when there is none.
std::optional<StationarySegment> quietestWindow(const std::vector<ImuSample>& samples,
                                                const DetectorOptions& detector, const AlignmentOptions& options,
                                                const AutoWindowOptions& auto_options = {});
// The same in four passes (segments, merge, trim, alignment of each candidate), holding sums only.
std::optional<StationarySegment> quietestWindow(const SamplePasses& passes, const DetectorOptions& detector,
                                                const AlignmentOptions& options,
                                                const AutoWindowOptions& auto_options = {});

}  // namespace sd
