#include "core/io/vectornav.hpp"

#include <cstdio>

#include "core/io/text_fields.hpp"

namespace sd::vectornav {

std::uint8_t checksum8(std::string_view body) {
  std::uint8_t x = 0;
  for (char c : body) x ^= static_cast<std::uint8_t>(c);
  return x;
}

std::uint16_t crc16(std::string_view body) {
  std::uint16_t crc = 0;
  for (char c : body) {
    crc ^= static_cast<std::uint16_t>(static_cast<std::uint8_t>(c) << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u) : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

namespace {
bool hexValue(std::string_view h, unsigned& v) {
  v = 0;
  if (h.empty()) return false;
  for (char c : h) {
    v <<= 4;
    if (c >= '0' && c <= '9') v |= static_cast<unsigned>(c - '0');
    else if (c >= 'A' && c <= 'F') v |= static_cast<unsigned>(c - 'A' + 10);
    else if (c >= 'a' && c <= 'f') v |= static_cast<unsigned>(c - 'a' + 10);
    else return false;
  }
  return true;
}
}  // namespace

Status parse(std::string_view line, Sentence& out, std::string& reason, bool& checksum_failure) {
  checksum_failure = false;
  if (line.size() < 7 || line.substr(0, 3) != "$VN") {
    reason = "not a VectorNav sentence (expected '$VN...')";
    return Status::Bad;
  }
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) {
    reason = "no checksum ('*XX') at the end of the sentence (cut line?)";
    return Status::Bad;
  }
  const std::string_view body = line.substr(1, star - 1);
  const std::string_view cs = line.substr(star + 1);
  unsigned given = 0;
  if (!(cs.size() == 2 || cs.size() == 4) || !hexValue(cs, given)) {
    reason = "checksum '" + std::string(cs.substr(0, 8)) + "' is not 2 or 4 hex digits";
    return Status::Bad;
  }
  const unsigned expected = cs.size() == 2 ? checksum8(body) : crc16(body);
  if (given != expected) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "bad checksum %0*X (expected %0*X)", static_cast<int>(cs.size()), given,
                  static_cast<int>(cs.size()), expected);
    reason = buf;
    checksum_failure = true;
    return Status::Bad;
  }
  const std::string_view head = body.substr(0, 5);  // VNIMU, VNYMR, ...
  std::size_t need = 0;
  if (head == "VNIMU") {
    out.kind = Kind::Imu;
    need = 11;
  } else if (head == "VNYMR") {
    out.kind = Kind::Ymr;
    need = 12;
  } else {
    reason = "sentence $" + std::string(head) + " carries no IMU data";
    return Status::OtherSentence;
  }
  if (body.size() < 6 || body[5] != ',') {
    reason = "expected ',' after $" + std::string(head);
    return Status::Bad;
  }
  double v[12];
  std::string_view f[13];
  const std::size_t n = text::splitFields(body.substr(6), f, 13);
  if (n != need) {
    reason = "$" + std::string(head) + ": expected " + std::to_string(need) + " fields, found " + std::to_string(n);
    return Status::Bad;
  }
  for (std::size_t i = 0; i < need; ++i) {
    const auto st = text::parseDouble(f[i], v[i]);
    if (st != text::NumberStatus::Ok) {
      reason = "$" + std::string(head) + " field " + std::to_string(i + 1) +
               (st == text::NumberStatus::NotFinite ? ": non-finite value '" : ": not a number: '") +
               std::string(f[i]) + "'";
      return Status::Bad;
    }
  }
  const std::size_t o = out.kind == Kind::Ymr ? 3 : 0;
  if (out.kind == Kind::Ymr) {
    out.yaw_deg = v[0];
    out.pitch_deg = v[1];
    out.roll_deg = v[2];
  }
  out.mag_gauss = {v[o], v[o + 1], v[o + 2]};
  out.accel_m_s2 = {v[o + 3], v[o + 4], v[o + 5]};
  out.gyro_rad_s = {v[o + 6], v[o + 7], v[o + 8]};
  if (out.kind == Kind::Imu) {
    out.temperature_c = v[9];
    out.pressure_kpa = v[10];
  }
  return Status::Ok;
}

std::string formatImu(const Eigen::Vector3d& mag_gauss, const Eigen::Vector3d& accel_m_s2,
                      const Eigen::Vector3d& gyro_rad_s, double temperature_c, double pressure_kpa) {
  // The unit's own field widths (+DD.DDDD and the like) would round the rates to 1e-6 rad/s; the
  // emulator keeps 9 significant digits so a replay of its file matches within float precision.
  char body[320];
  std::snprintf(body, sizeof body, "VNIMU,%+.6g,%+.6g,%+.6g,%+.9g,%+.9g,%+.9g,%+.9g,%+.9g,%+.9g,%+.6g,%+.6g",
                mag_gauss.x(), mag_gauss.y(), mag_gauss.z(), accel_m_s2.x(), accel_m_s2.y(), accel_m_s2.z(),
                gyro_rad_s.x(), gyro_rad_s.y(), gyro_rad_s.z(), temperature_c, pressure_kpa);
  char out[340];
  std::snprintf(out, sizeof out, "$%s*%02X\r\n", body, checksum8(body));
  return out;
}

}  // namespace sd::vectornav
