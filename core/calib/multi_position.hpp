#pragma once
// Multi-position accelerometer calibration (Tedaldi, Pretto, Menegatti 2014, as in imu_tk): the model
// a' = T K (a - b) with b the biases, K = diag(s) the scale factors and the upper-triangular
// misalignment T = [1 -a_yz a_zy; 0 1 -a_zx; 0 0 1] (the body frame is tied to the accelerometer x axis
// and the x-y plane, which fixes the unobservable rotation). Fitted by Levenberg-Marquardt so that
// |a'| = g at every static pose; needs >= 12 distinct poses (9 unknowns plus redundancy).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/calib/stationary_search.hpp"

namespace sd {

struct AccelCalibration {
  Eigen::Vector3d bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d misalignment_rad = Eigen::Vector3d::Zero();  // a_yz, a_zy, a_zx
  double residual_rms_m_s2 = 0.0;  // of |a'| - g over the poses, after the fit
  double initial_rms_m_s2 = 0.0;   // of |a| - g before
  int iterations = 0;
  std::size_t poses = 0;

  Eigen::Matrix3d misalignmentMatrix() const;
  Eigen::Vector3d apply(const Eigen::Vector3d& raw_m_s2) const;  // T K (a - b)
};

struct MultiPositionOptions {
  double g_m_s2 = 9.80665;
  std::size_t min_poses = 12;
  int max_iterations = 200;
  double min_distinct_angle_rad = 0.1745;  // poses closer than 10 deg count as one
};

// Fits the model to the mean specific force of each static pose. nullopt with `error` when there are
// too few distinct poses or the fit does not converge.
std::optional<AccelCalibration> calibrateAccelerometers(const std::vector<Eigen::Vector3d>& pose_means_m_s2,
                                                        const MultiPositionOptions& options, std::string& error);

// Mean specific force of every stationary segment of at least min_pose_s (trimmed by margin_s).
std::vector<Eigen::Vector3d> staticPoseMeans(const std::vector<ImuSample>& samples, const DetectorOptions& detector,
                                             double min_pose_s, double margin_s,
                                             std::vector<StationarySegment>* segments = nullptr);
std::vector<Eigen::Vector3d> staticPoseMeans(const SamplePasses& passes, const DetectorOptions& detector,
                                             double min_pose_s, double margin_s,
                                             std::vector<StationarySegment>* segments = nullptr);

// Number of pose directions at least min_angle_rad apart (greedy).
std::size_t distinctPoses(const std::vector<Eigen::Vector3d>& pose_means, double min_angle_rad);

}  // namespace sd
