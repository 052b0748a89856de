#pragma once
// VectorNav ASCII output sentences (VN-100 User Manual UM001, sections 3.8 and 7.2; docs/formats.md):
//   $VNIMU,MagX,MagY,MagZ,AccelX,AccelY,AccelZ,GyroX,GyroY,GyroZ,Temp,Pressure*CS
//   $VNYMR,Yaw,Pitch,Roll,MagX,MagY,MagZ,AccelX,AccelY,AccelZ,GyroX,GyroY,GyroZ*CS
// Magnetic field in gauss, acceleration in m/s^2, angular rate in rad/s, yaw/pitch/roll in degrees,
// temperature in C, pressure in kPa. CS is the 8-bit XOR of the bytes between '$' and '*' as two hex
// digits, or a 16-bit CRC16-CCITT as four (the unit's SerialChecksum setting). Sentences carry no time:
// the stream is timed by its rate (TextStreamDecoder). A unit at rest and level reads AccelZ ~ -9.8 m/s^2
// (the manual's example response), so the accelerations are specific force in the sensor frame as is.

#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace sd::vectornav {

enum class Kind { Imu, Ymr };

struct Sentence {
  Kind kind = Kind::Imu;
  Eigen::Vector3d mag_gauss = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_m_s2 = Eigen::Vector3d::Zero();  // specific force, sensor frame
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  double temperature_c = 0.0, pressure_kpa = 0.0;       // VNIMU only
  double yaw_deg = 0.0, pitch_deg = 0.0, roll_deg = 0.0;  // VNYMR only
};

enum class Status {
  Ok,
  OtherSentence,  // a valid-looking $VN sentence of another kind ($VNYPR, $VNERR, ...): not IMU data
  Bad,            // not a sentence, bad checksum, wrong field count, not a number: `reason` says which
};

// 8-bit checksum: XOR of every byte of `body` (the text between '$' and '*').
std::uint8_t checksum8(std::string_view body);
// 16-bit CRC16-CCITT (polynomial 0x1021, initial value 0, no reflection, as the manual's 3.8.3).
std::uint16_t crc16(std::string_view body);

// Parses one line (terminator removed). `checksum_failure` is set when the only fault was the checksum.
Status parse(std::string_view line, Sentence& out, std::string& reason, bool& checksum_failure);

// One $VNIMU sentence with an 8-bit checksum, "\r\n"-terminated (the emulator's output).
std::string formatImu(const Eigen::Vector3d& mag_gauss, const Eigen::Vector3d& accel_m_s2,
                      const Eigen::Vector3d& gyro_rad_s, double temperature_c, double pressure_kpa);

}  // namespace sd::vectornav
