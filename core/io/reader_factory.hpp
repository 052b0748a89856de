#pragma once
// One entry point that turns a path and a format name into a SampleReader.

#include <memory>
#include <string>
#include <vector>

#include "core/io/dmu_protocol.hpp"
#include "core/io/sample_reader.hpp"
#include "core/io/sign_check.hpp"
#include "core/io/text_sample_reader.hpp"
#include "core/nav/units.hpp"

namespace sd {

struct ReaderOptions {
  std::string format = "auto";  // auto, gyroview, csv, increments, dmu
  ErrorPolicy policy = ErrorPolicy::SkipAndCount;
  double g_m_s2 = units::kStandardGravity_m_s2;    // the g of accelerations given in g
  AccelSign accel_sign = AccelSign::FormatDefault;  // gyroview, dmu: negated; csv: specific force
  // dmu: ranges (RR, GR) and the nominal packet rate used to detect lost packets.
  double rate_range_deg_s = dmu::kDefaultRateRange_deg_s;
  double accel_range_g = dmu::kDefaultAccelRange_g;
  double nominal_rate_hz = 207.0;
  // csv: column names replacing the file's header, comma-separated, same syntax as a header
  // ("time [s],gyro_x [deg/s],...", "-" skips a column); empty = use the header.
  std::string columns;
  // csv: units overriding the header's ("s", "ms", "us", "ns"; "rad/s", "deg/s"; "m/s^2", "g").
  std::string time_unit, gyro_unit, accel_unit;
  // csv: the nominal sample rate (0 = unknown): time from the row index when there is no time column,
  // from a sample counter, or when the stamps are too coarse or irregular for it (csv_reader.hpp).
  double sample_rate_hz = 0.0;
  // Text formats: readings beyond these are bad rows (text_sample_reader.hpp, PlausibleRange).
  PlausibleRange range;
  // Every format: the sensor -> body axes SPEC (core/nav/axes_map.hpp, "x,-y,-z" for a z-up sensor)
  // applied to every sample read; empty = the sensor's axes are the body's.
  std::string axes;
};

// Names accepted by openReader, for --help texts.
std::vector<std::string> readerFormatNames();

// The format `path` looks like ("gyroview", "csv", "increments", "dmu"), or empty with `error` saying
// why it cannot tell.
std::string detectFormat(const std::string& path, std::string& error);

// Returns a reader, or nullptr with `error` set ("file: reason") when the file or format is unusable.
std::unique_ptr<SampleReader> openReader(const std::string& path, const ReaderOptions& options,
                                         std::string& error);

}  // namespace sd
