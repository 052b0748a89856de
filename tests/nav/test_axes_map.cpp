// --axes SPEC: sensor -> body axes. A proper rotation applied to rates and specific force alike.

#include <gtest/gtest.h>

#include <Eigen/LU>

#include "core/nav/axes_map.hpp"

namespace sd {
namespace {

Eigen::Matrix3d parse(const std::string& spec) {
  std::string error;
  const auto c = parseAxesSpec(spec, error);
  EXPECT_TRUE(c.has_value()) << spec << ": " << error;
  return c.value_or(Eigen::Matrix3d::Constant(std::nan("")));
}

std::string refusal(const std::string& spec) {
  std::string error;
  const auto c = parseAxesSpec(spec, error);
  EXPECT_FALSE(c.has_value()) << spec;
  return error;
}

TEST(AxesMap, ZUpSensorIsHalfTurnAboutX) {
  // body x = sensor x, body y = -sensor y, body z = -sensor z: 180 deg about x.
  const Eigen::Matrix3d c = parse("x,-y,-z");
  EXPECT_TRUE(c.isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(parse("x,y,z").isIdentity());
  EXPECT_TRUE(parse(" X, -Y , -Z ").isApprox(c)) << "blanks and capitals";
  EXPECT_EQ(axesSpecString(c), "x,-y,-z");
}

TEST(AxesMap, PermutationsAreRotationsWithTheRightRows) {
  // body x = sensor y, body y = sensor x, body z = -sensor z: 180 deg about the x=y diagonal.
  const Eigen::Matrix3d c = parse("y,x,-z");
  EXPECT_NEAR(c.determinant(), 1.0, 1e-15);
  EXPECT_TRUE((c * c.transpose()).isIdentity(1e-15));
  const Eigen::Vector3d sensor(1.0, 2.0, 3.0);
  EXPECT_TRUE((c * sensor).isApprox(Eigen::Vector3d(2.0, 1.0, -3.0)));
  EXPECT_EQ(axesSpecString(c), "y,x,-z");
}

TEST(AxesMap, RefusesReflectionsAndMalformedSpecsNamingThem) {
  // Negating z alone (what "flip the accelerometer sign" amounts to on one axis) mirrors the track.
  const std::string r = refusal("x,y,-z");
  EXPECT_NE(r.find("'x,y,-z'"), std::string::npos) << r;
  EXPECT_NE(r.find("reflection"), std::string::npos) << r;
  EXPECT_NE(refusal("-x,-y,-z").find("reflection"), std::string::npos);
  EXPECT_NE(refusal("x,x,z").find("used twice"), std::string::npos);
  EXPECT_NE(refusal("x,-y").find("three axes"), std::string::npos);
  EXPECT_NE(refusal("x,-y,-z,x").find("three axes"), std::string::npos);
  EXPECT_NE(refusal("x,-w,z").find("'w'"), std::string::npos);
  EXPECT_NE(refusal("").find("three axes"), std::string::npos);
  EXPECT_NE(refusal("x,--y,-z").find("x, y or z"), std::string::npos);
}

TEST(AxesMap, GravitySuggestionReadsTheRestAsDown) {
  // At rest f points up; the suggestion must be a rotation that puts it on body -z, whichever sensor
  // axis (and sign) it lies on, tilted by a few degrees as a real unit is.
  const double g = 9.81;
  EXPECT_EQ(axesSpecString(axesForGravity({0.3, -0.2, g})), "x,-y,-z");   // z-up
  EXPECT_EQ(axesSpecString(axesForGravity({0.1, 0.2, -g})), "x,y,z");     // already z-down
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector3d f(0.4, -0.3, 0.2);
      f(axis) = sign * g;
      const Eigen::Matrix3d c = axesForGravity(f);
      EXPECT_NEAR(c.determinant(), 1.0, 1e-15) << axis << sign;
      EXPECT_LT((c * f).z(), -0.99 * g) << axis << sign;
      std::string error;
      EXPECT_TRUE(parseAxesSpec(axesSpecString(c), error)) << error;
    }
}

TEST(AxesMap, RotatesRatesAndSpecificForceAlike) {
  // A z-up sensor lying flat and turning left (counter-clockwise seen from above, +z rate in its frame)
  // is, in forward-right-down, at f = (0, 0, -g) and turning with a negative yaw rate.
  ImuSample s;
  s.dt_s = 0.01;
  s.gyro_rad_s = {0.0, 0.0, 0.5};
  s.accel_m_s2 = {0.0, 0.0, 9.81};
  rateToIncrement(s);
  applyAxes(s, parse("x,-y,-z"));
  EXPECT_TRUE(s.gyro_rad_s.isApprox(Eigen::Vector3d(0, 0, -0.5)));
  EXPECT_TRUE(s.accel_m_s2.isApprox(Eigen::Vector3d(0, 0, -9.81)));
  EXPECT_TRUE(s.dtheta_rad.isApprox(Eigen::Vector3d(0, 0, -0.005)));
  EXPECT_TRUE(s.dvel_m_s.isApprox(Eigen::Vector3d(0, 0, -0.0981)));

  // Increment-only samples: the rates (not valid) are left alone, the increments rotate.
  ImuSample inc;
  inc.dt_s = 0.01;
  inc.dtheta_rad = {0.001, 0.002, 0.003};
  inc.dvel_m_s = {0.01, 0.02, 0.03};
  applyAxes(inc, parse("y,x,-z"));
  EXPECT_TRUE(inc.dtheta_rad.isApprox(Eigen::Vector3d(0.002, 0.001, -0.003)));
  EXPECT_TRUE(inc.dvel_m_s.isApprox(Eigen::Vector3d(0.02, 0.01, -0.03)));
  EXPECT_TRUE(inc.gyro_rad_s.isZero());
}

}  // namespace
}  // namespace sd
