#include "core/io/dmu_decoder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/nav/axes_map.hpp"
#include "core/nav/units.hpp"

namespace sd {

namespace {
constexpr double kWrap_s = 65536.0 * dmu::kTimerTick_s;  // 51.8 ms: the timer's unambiguous span

std::string hex(unsigned v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%02X", v & 0xFFu);
  return b;
}
std::string fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}
}  // namespace

DmuDecoder::DmuDecoder(Options options) : opt_(std::move(options)), period_s_(1.0 / opt_.nominal_rate_hz) {
  buf_.reserve(4096);
}

void DmuDecoder::feed(const std::uint8_t* data, std::size_t n, double host_time_s) {
  counters_.bytes += n;
  host_time_s_ = host_time_s;
  buf_.insert(buf_.end(), data, data + n);
  decodeBuffered(false);
}

bool DmuDecoder::next(ImuSample& out) {
  if (out_.empty()) return false;
  out = out_.front().sample;
  last_offset_ = out_.front().offset;
  out_.pop_front();
  return true;
}

void DmuDecoder::markGap() {
  buf_offset_ += buf_.size();
  buf_.clear();
  in_sync_ = false;
  skipping_ = false;
  gap_pending_ = have_last_;
}

void DmuDecoder::finish() {
  decodeBuffered(true);
  const std::size_t left = buf_.size();
  if (skipping_) {
    problems_.add({opt_.source_name, 0, skip_start_,
                   skip_reason_ + "; the last " + std::to_string(skipped_ + left) + " bytes form no valid packet"});
    skipping_ = false;
  } else if (left > 0) {
    problems_.add({opt_.source_name, 0, buf_offset_,
                   "truncated packet: the stream ends " + std::to_string(left) + " bytes into a packet"});
  }
  buf_offset_ += left;
  buf_.clear();
}

void DmuDecoder::decodeBuffered(bool at_end) {
  constexpr std::size_t N = dmu::kPacketSize;
  std::size_t pos = 0;
  const std::size_t n = buf_.size();
  while (n - pos >= N) {
    const std::uint8_t* p = buf_.data() + pos;
    const std::uint64_t off = buf_offset_ + pos;
    if (dmu::isValidPacket(p)) {
      // Out of sync a lone match may be data that happens to sum right: wait for the next header.
      if (!in_sync_ && n - pos == N && !at_end) break;
      if (in_sync_ || n - pos == N || p[N] == dmu::kHeader) {
        if (skipping_) endSkip();
        emit(p, off);
        in_sync_ = true;
        pos += N;
        continue;
      }
    }
    skipByte(p, off);
    ++pos;
  }
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos));
  buf_offset_ += pos;
}

void DmuDecoder::skipByte(const std::uint8_t* p, std::uint64_t offset) {
  const bool bad_sum = p[0] == dmu::kHeader && p[dmu::kPacketSize - 1] != dmu::checksum(p);
  if (bad_sum) ++counters_.checksum_failures;
  if (!skipping_) {
    skipping_ = true;
    skip_start_ = offset;
    skipped_ = 0;
    if (bad_sum) {
      skip_reason_ = "bad checksum " + hex(p[dmu::kPacketSize - 1]) + " (expected " + hex(dmu::checksum(p)) + ")";
    } else if (p[0] != dmu::kHeader) {
      skip_reason_ = "expected header 0xFF, found " + hex(p[0]);
    } else {
      skip_reason_ = "packet not followed by a header";
    }
  }
  ++skipped_;
  in_sync_ = false;
}

void DmuDecoder::endSkip() {
  ++counters_.resyncs;
  problems_.add({opt_.source_name, 0, skip_start_,
                 skip_reason_ + "; resynchronised after skipping " + std::to_string(skipped_) + " bytes"});
  recovered_ = true;
  bytes_skipped_before_next_ = skipped_;
  skipping_ = false;
}

double DmuDecoder::intervalFor(std::uint16_t timer, std::uint64_t offset, std::uint32_t& flags) {
  using namespace sample_flags;
  const double T = period_s_;
  if (!have_last_) return T;
  auto lost = [&](double dt, const std::string& how) {
    // Clamped in double first: host time is the caller's and may jump arbitrarily.
    const double n = std::clamp(std::round(dt / T) - 1.0, 0.0, 1e15);
    counters_.lost_packets += static_cast<std::uint64_t>(n);
    notes_.add({opt_.source_name, 0, offset,
                "about " + std::to_string(static_cast<std::uint64_t>(n)) + " packets lost: " + how});
    flags |= kGap;
    return dt;
  };
  const double host_dt = host_time_s_ - last_host_s_;
  if (gap_pending_) {
    flags |= kHostTime;
    const double dt = host_dt > 0.0 ? host_dt : T;
    return lost(dt, "link gap, interval " + fixed(dt, 4) + " s from host time");
  }
  const std::uint32_t ticks = dmu::timerElapsed(last_timer_, timer);
  const double dev_dt = ticks * dmu::kTimerTick_s;
  // Ten or more lost: the timer alone cannot tell (it may have wrapped). Host time first...
  if (host_dt - dev_dt > 9.5 * T) {
    flags |= kHostTime;
    return lost(host_dt, "interval " + fixed(host_dt, 4) + " s from host time (the timer wraps every 51.8 ms)");
  }
  // ...else the bytes lost while out of sync (recorded files have no host time): the number of timer
  // wraps that makes the interval closest to the skipped packets' span.
  const double skipped_packets = static_cast<double>(bytes_skipped_before_next_) / dmu::kPacketSize;
  if (skipped_packets >= 9.5) {
    const double k = std::max(0.0, std::round(((skipped_packets + 1.0) * T - dev_dt) / kWrap_s));
    const double dt = dev_dt + k * kWrap_s;
    return lost(dt, "interval " + fixed(dt, 4) + " s from the timer and " +
                        std::to_string(bytes_skipped_before_next_) + " skipped bytes");
  }
  if (dev_dt > 1.5 * T) {
    return lost(dev_dt, "timer step " + std::to_string(ticks) + " counts = " + fixed(dev_dt * 1e3, 3) + " ms");
  }
  if (dev_dt < 0.5 * T) {
    ++counters_.timestamp_anomalies;
    notes_.add({opt_.source_name, 0, offset,
                "timer step " + std::to_string(ticks) + " counts (" + fixed(dev_dt * 1e3, 3) +
                    " ms) is under half the nominal period: nominal interval used"});
    return T;
  }
  return dev_dt;
}

void DmuDecoder::emit(const std::uint8_t* p, std::uint64_t offset) {
  const dmu::RawPacket raw = dmu::decodePacket(p);
  std::uint32_t flags = sample_flags::kHasRaw | (recovered_ ? sample_flags::kChecksumRecovered : 0u);
  const double dt = intervalFor(raw.timer, offset, flags);

  Pending out{ImuSample{}, offset};
  ImuSample& s = out.sample;
  time_s_ += dt;
  s.time_s = time_s_;
  s.dt_s = dt;
  const double accel_sign = opt_.negate_accel ? -1.0 : 1.0;
  for (int i = 0; i < 3; ++i) {
    s.raw[static_cast<std::size_t>(i)] = raw.rate[static_cast<std::size_t>(i)];
    s.raw[static_cast<std::size_t>(i + 3)] = raw.accel[static_cast<std::size_t>(i)];
    s.gyro_rad_s[i] = units::degToRad(dmu::rateDegS(raw.rate[static_cast<std::size_t>(i)], opt_.rate_range_deg_s));
    s.accel_m_s2[i] =
        accel_sign * dmu::accelG(raw.accel[static_cast<std::size_t>(i)], opt_.accel_range_g) * opt_.g_m_s2;
  }
  s.raw[6] = raw.temperature;
  s.raw[7] = raw.timer;
  s.temperature_c = dmu::temperatureC(raw.temperature);
  rateToIncrement(s);
  if (opt_.C_body_sensor) applyAxes(s, *opt_.C_body_sensor);
  s.flags |= flags;
  out_.push_back(std::move(out));

  ++counters_.packets;
  have_last_ = true;
  gap_pending_ = false;
  recovered_ = false;
  bytes_skipped_before_next_ = 0;
  last_timer_ = raw.timer;
  last_host_s_ = host_time_s_;
}

}  // namespace sd
