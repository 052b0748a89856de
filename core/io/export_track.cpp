#include "core/io/export_track.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "core/io/output_file.hpp"

namespace sd {

namespace {

std::string format(const char* fmt, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::size_t nearest(const std::vector<TrackPoint>& p, double t) {
  const auto it = std::lower_bound(p.begin(), p.end(), t, [](const TrackPoint& a, double v) { return a.time_s < v; });
  const auto hi = static_cast<std::size_t>(it - p.begin());
  if (hi == 0) return 0;
  if (hi >= p.size()) return p.size() - 1;
  return t - p[hi - 1].time_s <= p[hi].time_s - t ? hi - 1 : hi;
}

std::string when(const ExportAnnotation& a) {
  char buf[96];
  if (a.end_s > a.start_s) std::snprintf(buf, sizeof buf, "device time %.3f .. %.3f s", a.start_s, a.end_s);
  else std::snprintf(buf, sizeof buf, "device time %.3f s", a.start_s);
  return buf;
}

bool save(const std::string& path, const std::string& text, std::string& error) {
  OutputFile out;
  if (out.open(path, true) && out.check(std::fwrite(text.data(), 1, text.size(), out.get()) == text.size()) &&
      out.commit())
    return true;
  return error = out.error(), false;
}

}  // namespace

std::vector<std::size_t> decimateTrack(const std::vector<TrackPoint>& points, double min_interval_s) {
  std::vector<std::size_t> keep;
  // A microsecond of slack: sample times are sums of rounded intervals, and 10 samples of 0.01 s must
  // count as 0.1 s (far below any sample interval, so no extra point is taken).
  const double due_s = min_interval_s - 1e-6;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const bool gap_end = i + 1 < points.size() && points[i + 1].break_before;
    if (keep.empty() || points[i].break_before || gap_end || points[i].time_s - points[keep.back()].time_s >= due_s)
      keep.push_back(i);
  }
  if (!points.empty() && keep.back() != points.size() - 1) keep.push_back(points.size() - 1);
  return keep;
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n' || c == '\r') out += c;
    }
  }
  return out;
}

bool writeKml(const std::string& path, const std::vector<TrackPoint>& points,
              const std::vector<ExportAnnotation>& annotations, const TrackOptions& options, std::string& error) {
  if (points.empty()) return error = path + ": no track points to write", false;
  std::string t = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n";
  t += "<name>" + xmlEscape(options.name) + "</name>\n";
  t += "<Style id=\"track\"><LineStyle><color>ffb4771f</color><width>3</width></LineStyle></Style>\n";
  t += "<Placemark>\n<name>" + xmlEscape(options.name) + "</name>\n<styleUrl>#track</styleUrl>\n";
  const bool breaks = std::any_of(points.begin(), points.end(), [](const TrackPoint& p) { return p.break_before; });
  const char* line_open = "<LineString>\n<tessellate>1</tessellate>\n<coordinates>\n";
  const char* line_close = "</coordinates>\n</LineString>\n";
  if (breaks) t += "<MultiGeometry>\n";
  t += line_open;
  // KML order is longitude,latitude,height.
  bool first = true;
  for (const std::size_t i : decimateTrack(points, options.min_interval_s)) {
    if (points[i].break_before && !first) t += std::string(line_close) + line_open;
    first = false;
    t += format("%.9f,%.9f,%.3f\n", points[i].lon_deg, points[i].lat_deg, points[i].height_m);
  }
  t += line_close;
  if (breaks) t += "</MultiGeometry>\n";
  t += "</Placemark>\n";
  for (const ExportAnnotation& a : annotations) {
    const TrackPoint& p = points[nearest(points, a.start_s)];
    t += "<Placemark>\n<name>" + xmlEscape(a.label) + "</name>\n<description>" + xmlEscape(when(a)) +
         "</description>\n<Point><coordinates>" + format("%.9f,%.9f,%.3f", p.lon_deg, p.lat_deg, p.height_m) +
         "</coordinates></Point>\n</Placemark>\n";
  }
  t += "</Document>\n</kml>\n";
  return save(path, t, error);
}

bool writeGpx(const std::string& path, const std::vector<TrackPoint>& points,
              const std::vector<ExportAnnotation>& annotations, const TrackOptions& options, std::string& error) {
  if (points.empty()) return error = path + ": no track points to write", false;
  std::string t = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<gpx version=\"1.1\" creator=\"Strapdown Studio\" "
                  "xmlns=\"http://www.topografix.com/GPX/1/1\">\n";
  t += "<metadata><name>" + xmlEscape(options.name) + "</name></metadata>\n";
  // GPX 1.1 orders waypoints before tracks.
  for (const ExportAnnotation& a : annotations) {
    const TrackPoint& p = points[nearest(points, a.start_s)];
    t += format("<wpt lat=\"%.9f\" lon=\"%.9f\"><ele>%.3f</ele>", p.lat_deg, p.lon_deg, p.height_m) + "<name>" +
         xmlEscape(a.label) + "</name><desc>" + xmlEscape(when(a)) + "</desc></wpt>\n";
  }
  t += "<trk><name>" + xmlEscape(options.name) + "</name><trkseg>\n";
  bool first = true;
  for (const std::size_t i : decimateTrack(points, options.min_interval_s)) {
    if (points[i].break_before && !first) t += "</trkseg><trkseg>\n";
    first = false;
    t += format("<trkpt lat=\"%.9f\" lon=\"%.9f\"><ele>%.3f</ele></trkpt>\n", points[i].lat_deg, points[i].lon_deg,
                points[i].height_m);
  }
  t += "</trkseg></trk>\n</gpx>\n";
  return save(path, t, error);
}

}  // namespace sd
