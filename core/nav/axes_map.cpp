#include "core/nav/axes_map.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>

namespace sd {

std::optional<Eigen::Matrix3d> parseAxesSpec(const std::string& spec, std::string& error) {
  const std::string what = "--axes '" + spec + "': ";
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  std::istringstream in(spec);
  std::string item;
  int row = 0;
  bool used[3] = {false, false, false};
  while (std::getline(in, item, ',')) {
    // Trim blanks so "x, -y, -z" works.
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    item = b == std::string::npos ? std::string() : item.substr(b, e - b + 1);
    if (row >= 3) return error = what + "expected three axes (body x, y, z), got more", std::nullopt;
    double sign = 1.0;
    if (!item.empty() && (item[0] == '-' || item[0] == '+')) {
      sign = item[0] == '-' ? -1.0 : 1.0;
      item.erase(0, 1);
    }
    if (item.size() != 1 || (item[0] != 'x' && item[0] != 'y' && item[0] != 'z' && item[0] != 'X' &&
                             item[0] != 'Y' && item[0] != 'Z'))
      return error = what + "axis " + std::to_string(row + 1) + " must be x, y or z with an optional sign, got '" +
                     item + "'",
             std::nullopt;
    const int col = (item[0] | 0x20) - 'x';
    if (used[col]) return error = what + "sensor axis " + item + " used twice", std::nullopt;
    used[col] = true;
    c(row, col) = sign;
    ++row;
  }
  if (row != 3) return error = what + "expected three axes (body x, y, z), e.g. x,-y,-z", std::nullopt;
  if (c.determinant() < 0.0)
    return error = what + "is a reflection (determinant -1), not a rotation: rates and accelerations would "
                          "disagree and the track would come out mirrored; flip one more axis (e.g. x,-y,-z "
                          "for a z-up sensor)",
           std::nullopt;
  return c;
}

std::string axesSpecString(const Eigen::Matrix3d& c) {
  std::string s;
  for (int r = 0; r < 3; ++r) {
    if (r) s += ',';
    for (int k = 0; k < 3; ++k) {
      if (c(r, k) == 0.0) continue;
      if (c(r, k) < 0.0) s += '-';
      s += static_cast<char>('x' + k);
    }
  }
  return s;
}

Eigen::Matrix3d axesForGravity(const Eigen::Vector3d& f) {
  Eigen::Index up = 0;
  f.cwiseAbs().maxCoeff(&up);
  const double up_sign = f(up) > 0.0 ? 1.0 : -1.0;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();  // rows: body axes in sensor coordinates
  c.row(2) = -up_sign * Eigen::Vector3d::Unit(up).transpose();
  c.row(0) = Eigen::Vector3d::Unit(up == 0 ? 1 : 0).transpose();
  c.row(1) = c.row(2).cross(c.row(0));
  return c;
}

void applyAxes(ImuSample& s, const Eigen::Matrix3d& c) {
  s.dtheta_rad = c * s.dtheta_rad;
  s.dvel_m_s = c * s.dvel_m_s;
  if (s.has(sample_flags::kHasRates)) {
    s.gyro_rad_s = c * s.gyro_rad_s;
    s.accel_m_s2 = c * s.accel_m_s2;
  }
}

}  // namespace sd
