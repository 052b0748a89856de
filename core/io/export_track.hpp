#pragma once
// The track of a solution as KML 2.2 (Google Earth) or GPX 1.1 (GPS tools), for runs whose start is
// geodetic. Decimated to one point per `min_interval_s` of device time (first and last always kept):
// 10 Hz keeps a walking-pace cart's path to centimetres without a point per 207 Hz sample. Annotations
// become placemarks / waypoints at the solution sample nearest their start. Coordinates are printed
// with 9 decimals of a degree (0.1 mm), heights with 3 (1 mm). Names are XML-escaped. No Qt.

#include <string>
#include <vector>

#include "core/io/export_run.hpp"

namespace sd {

struct TrackPoint {
  double time_s = 0.0;  // device time, ascending
  double lat_deg = 0.0, lon_deg = 0.0, height_m = 0.0;
  bool break_before = false;  // a link gap lies between the previous point and this one
};

struct TrackOptions {
  std::string name = "strapdown track";  // document / track name
  double min_interval_s = 0.1;
};

// Indices of `points` kept: the first, every one at least `min_interval_s` (less 1 us for rounding)
// after the last kept, the last, and both ends of every gap (the points either side of a break).
// A track with breaks is written as one line per stretch: a KML MultiGeometry of LineStrings, one GPX
// <trkseg> each (what GPS tools show as a lost fix).
std::vector<std::size_t> decimateTrack(const std::vector<TrackPoint>& points, double min_interval_s);

// Text for XML character data and attribute values: & < > " ' as entities; control characters that
// XML 1.0 does not allow (below 0x20 except tab, line feed, carriage return) dropped.
std::string xmlEscape(const std::string& s);

// False with `error` = "path: reason" (also for an empty track).
bool writeKml(const std::string& path, const std::vector<TrackPoint>& points,
              const std::vector<ExportAnnotation>& annotations, const TrackOptions& options, std::string& error);
bool writeGpx(const std::string& path, const std::vector<TrackPoint>& points,
              const std::vector<ExportAnnotation>& annotations, const TrackOptions& options, std::string& error);

}  // namespace sd
