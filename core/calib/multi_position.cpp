#include "core/calib/multi_position.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/calib/segment_stream.hpp"

namespace sd {

namespace {
using Params = Eigen::Matrix<double, 9, 1>;  // a_yz a_zy a_zx s_x s_y s_z b_x b_y b_z

AccelCalibration fromParams(const Params& p) {
  AccelCalibration c;
  c.misalignment_rad = p.segment<3>(0);
  c.scale = p.segment<3>(3);
  c.bias_m_s2 = p.segment<3>(6);
  return c;
}

Eigen::VectorXd residuals(const Params& p, const std::vector<Eigen::Vector3d>& a, double g) {
  const AccelCalibration c = fromParams(p);
  Eigen::VectorXd r(static_cast<int>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) r(static_cast<int>(i)) = c.apply(a[i]).norm() - g;
  return r;
}

double rms(const Eigen::VectorXd& r) { return r.size() ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0; }
}  // namespace

Eigen::Matrix3d AccelCalibration::misalignmentMatrix() const {
  Eigen::Matrix3d t;
  t << 1.0, -misalignment_rad(0), misalignment_rad(1),  //
      0.0, 1.0, -misalignment_rad(2),                    //
      0.0, 0.0, 1.0;
  return t;
}

Eigen::Vector3d AccelCalibration::apply(const Eigen::Vector3d& raw) const {
  return misalignmentMatrix() * scale.asDiagonal() * (raw - bias_m_s2);
}

std::size_t distinctPoses(const std::vector<Eigen::Vector3d>& pose_means, double min_angle_rad) {
  std::vector<Eigen::Vector3d> kept;
  for (const auto& a : pose_means) {
    if (a.norm() == 0) continue;
    const Eigen::Vector3d u = a.normalized();
    bool close = false;
    for (const auto& k : kept) close = close || std::acos(std::clamp(u.dot(k), -1.0, 1.0)) < min_angle_rad;
    if (!close) kept.push_back(u);
  }
  return kept.size();
}

std::optional<AccelCalibration> calibrateAccelerometers(const std::vector<Eigen::Vector3d>& a,
                                                        const MultiPositionOptions& o, std::string& error) {
  const std::size_t distinct = distinctPoses(a, o.min_distinct_angle_rad);
  if (distinct < o.min_poses) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "%zu static poses (%zu distinct, >= %.0f deg apart); need at least %zu distinct",
                  a.size(), distinct, o.min_distinct_angle_rad * 57.29577951308232, o.min_poses);
    error = buf;
    return std::nullopt;
  }
  Params p;
  p << 0, 0, 0, 1, 1, 1, 0, 0, 0;
  Eigen::VectorXd r = residuals(p, a, o.g_m_s2);
  const double initial = rms(r);
  double lambda = 1e-3;
  int it = 0;
  bool converged = false;
  for (; it < o.max_iterations; ++it) {
    // Central-difference Jacobian (9 columns): residuals are smooth and cheap.
    Eigen::MatrixXd J(r.size(), 9);
    for (int j = 0; j < 9; ++j) {
      const double h = 1e-6 * (j >= 6 ? o.g_m_s2 : 1.0);
      Params pp = p, pm = p;
      pp(j) += h;
      pm(j) -= h;
      J.col(j) = (residuals(pp, a, o.g_m_s2) - residuals(pm, a, o.g_m_s2)) / (2 * h);
    }
    const Eigen::Matrix<double, 9, 9> JtJ = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, 9, 9> A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Params step = A.ldlt().solve(-g);
      const Params cand = p + step;
      const Eigen::VectorXd rc = residuals(cand, a, o.g_m_s2);
      if (rc.squaredNorm() < r.squaredNorm()) {
        const bool tiny = step.cwiseAbs().maxCoeff() < 1e-12;
        p = cand;
        r = rc;
        lambda = std::max(lambda / 10.0, 1e-12);
        improved = true;
        converged = tiny;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || converged) {
      converged = true;  // no descent left: at a minimum to working precision
      break;
    }
  }
  if (!converged) {
    error = "Levenberg-Marquardt did not converge in " + std::to_string(o.max_iterations) + " iterations";
    return std::nullopt;
  }
  AccelCalibration c = fromParams(p);
  c.residual_rms_m_s2 = rms(r);
  c.initial_rms_m_s2 = initial;
  c.iterations = it + 1;
  c.poses = a.size();
  return c;
}

std::vector<Eigen::Vector3d> staticPoseMeans(const std::vector<ImuSample>& samples, const DetectorOptions& detector,
                                             double min_pose_s, double margin_s,
                                             std::vector<StationarySegment>* segments) {
  return staticPoseMeans(passesOver(samples), detector, min_pose_s, margin_s, segments);
}

// Two passes: the segments, then each one's trimmed mean. A sample after the first kept one waits in
// `pending` until a later sample shows it is not in the trimmed tail (at most margin_s of samples).
std::vector<Eigen::Vector3d> staticPoseMeans(const SamplePasses& passes, const DetectorOptions& detector,
                                             double min_pose_s, double margin_s,
                                             std::vector<StationarySegment>* segments) {
  const auto segs = findStationarySegments(passes, detector, min_pose_s + 2 * margin_s);
  std::vector<Eigen::Vector3d> out;
  if (segs.empty()) return out;
  struct Pose {
    SegmentTrim trim;
    Eigen::Vector3d dv = Eigen::Vector3d::Zero();
    double dt = 0.0;
    std::vector<std::pair<Eigen::Vector3d, double>> pending;
  };
  std::vector<Pose> poses;
  for (const auto& seg : segs) poses.push_back({SegmentTrim(seg, margin_s), Eigen::Vector3d::Zero(), 0.0, {}});
  visitSegments(passes, segs, [&](std::size_t i, std::size_t k, const ImuSample& s) {
    Pose& p = poses[i];
    const auto v = p.trim.add(k, s);
    if (v == SegmentTrim::Verdict::Tail) {
      p.pending.emplace_back(s.dvel_m_s, s.dt_s);
    } else if (v == SegmentTrim::Verdict::Kept) {
      for (const auto& [dv, dt] : p.pending) p.dv += dv, p.dt += dt;
      p.pending.clear();
      p.dv += s.dvel_m_s, p.dt += s.dt_s;
    }
  });
  for (const Pose& p : poses) {
    const StationarySegment seg = p.trim.result();
    if (seg.end <= seg.begin) continue;
    if (!(p.dt > 0)) continue;
    out.push_back(p.dv / p.dt);
    if (segments) segments->push_back(seg);
  }
  return out;
}

}  // namespace sd
