// Fuzzes the VectorNav sentence parser: any line either parses to finite values with a checksum that
// really matches, or is refused with a reason; never a crash.
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/io/vectornav.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  sd::vectornav::Sentence v;
  std::string reason;
  bool checksum_failure = false;
  const auto st = sd::vectornav::parse(line, v, reason, checksum_failure);
  if (st == sd::vectornav::Status::Ok) {
    if (!v.accel_m_s2.allFinite() || !v.gyro_rad_s.allFinite() || !v.mag_gauss.allFinite()) __builtin_trap();
    const std::size_t star = line.rfind('*');
    const std::string_view body = line.substr(1, star - 1), cs = line.substr(star + 1);
    const unsigned want = cs.size() == 2 ? sd::vectornav::checksum8(body) : sd::vectornav::crc16(body);
    if (std::stoul(std::string(cs), nullptr, 16) != want) __builtin_trap();
    // Formatting what was parsed gives a sentence that parses again.
    const std::string again = sd::vectornav::formatImu(v.mag_gauss, v.accel_m_s2, v.gyro_rad_s,
                                                       std::isfinite(v.temperature_c) ? v.temperature_c : 0.0,
                                                       std::isfinite(v.pressure_kpa) ? v.pressure_kpa : 0.0);
    sd::vectornav::Sentence w;
    if (sd::vectornav::parse(std::string_view(again).substr(0, again.size() - 2), w, reason, checksum_failure) !=
        sd::vectornav::Status::Ok) {
      __builtin_trap();
    }
  } else if (reason.empty()) {
    __builtin_trap();
  }
  return 0;
}
