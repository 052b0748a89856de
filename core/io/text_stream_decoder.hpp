#pragma once
// Line-oriented text from a live link (serial or UDP) -> samples. Bytes arrive in arbitrary pieces;
// lines end at '\n' or '\r' (any mix: "\r\n", "\n\r", lone CR or LF), or at the end of a UDP datagram.
// Each line is one of:
//   - blank or a '#' comment: skipped;
//   - text protocol: a header (first field not a number, names that csv_columns maps): recognised and
//     counted; it sets the mapping unless the operator gave one (--columns wins, as for files);
//   - text protocol: a data row, parsed by TextLineParser with the mapping in use (the file reader's);
//   - vectornav protocol: a $VNIMU / $VNYMR sentence with a valid checksum (vectornav.hpp);
//   - anything else: a bad line, counted and reported with the reason, never data.
// Non-text bytes (control characters, invalid UTF-8: the noise of a wrong baud rate), lines longer than
// max_line_bytes and a partial line cut by a link loss are bad lines too.
// Rows with readings beyond Options::range (PlausibleRange, as in the file readers) are bad lines; at
// finish() an unterminated last row whose last number is shorter than the row before's is a cut line.
// Accepted rows then go through RowSequencer (time order, one bad stamp or a gap, intervals, rate ->
// increment) exactly as in TextSampleReader: the first row is held back until the second gives its
// interval, and a row that jumps ahead until the next tells whether it was one bad stamp. So the
// bytes of a recording read by the csv file reader and by this decoder give the same samples.
//
// Rows without a time column (and every VectorNav sentence) are timed as row_index / sample_rate_hz,
// where every row-like rejected line (bad field count, number or checksum; a cut line) takes its index
// too, as it stands for a sample the device sent. After markGap() (link loss) the next row's interval
// is the host time elapsed (kGap | kHostTime): rows skipped by the outage are counted as lost, and a
// device whose clock restarted (time not after the last) is re-based instead of rejected.
//
// No Qt, no I/O: the live source feeds it, the fuzzer and the tests drive it directly.

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/csv_columns.hpp"
#include "core/io/input_problem.hpp"
#include "core/io/plausible_range.hpp"
#include "core/io/row_sequencer.hpp"
#include "core/io/text_line_parser.hpp"
#include "core/nav/imu_sample.hpp"
#include "core/nav/units.hpp"

#include <Eigen/Core>

namespace sd {

class TextStreamDecoder {
 public:
  enum class Protocol { Text, VectorNav };
  struct Options {
    Protocol protocol = Protocol::Text;
    std::string columns;  // the operator's mapping (names as in a header); empty: from the device's header
    UnitOverrides units;
    double g_m_s2 = units::kStandardGravity_m_s2;
    bool negate_accel = false;
    double sample_rate_hz = 0.0;  // times rows without a time column; required for VectorNav
    std::size_t max_line_bytes = 1024;
    bool datagram_ends_line = false;  // UDP: the end of a datagram ends a line
    std::string source_name = "stream";
    std::string axes;  // --axes SPEC (sensor -> body, core/nav/axes_map.hpp); empty: the sensor's axes are body
    PlausibleRange range;  // readings beyond it are bad lines, as in the file readers
  };
  struct Counters {
    std::uint64_t bytes = 0;
    std::uint64_t lines = 0;        // non-blank lines seen
    std::uint64_t samples = 0;      // delivered
    std::uint64_t bad_lines = 0;    // every rejected line, whatever the reason (the sum of the below + others)
    std::uint64_t non_text_lines = 0;
    std::uint64_t overlong_lines = 0;
    std::uint64_t cut_lines = 0;        // partial line dropped at a link loss
    std::uint64_t unmapped_lines = 0;   // data before any mapping
    std::uint64_t checksum_failures = 0;
    std::uint64_t time_anomalies = 0;   // duplicate or backward time
    std::uint64_t implausible_lines = 0;  // readings or time beyond Options::range
    std::uint64_t header_lines = 0;
    std::uint64_t other_sentences = 0;  // valid VectorNav sentences without IMU data
    std::uint64_t resyncs = 0;          // a sentence found after garbage on its line
    std::uint64_t lost_samples = 0;     // estimated rows missing at gaps
  };

  explicit TextStreamDecoder(Options options);

  // False with `error` when the operator's mapping cannot be used (unknown unit, no time column and no
  // sample rate, VectorNav without a rate...): the session cannot start.
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  void feed(const std::uint8_t* data, std::size_t n, double host_time_s);
  void endDatagram(double host_time_s);  // with datagram_ends_line
  bool next(ImuSample& out);
  // Link lost: drops (and counts) the partial line; the next row is a gap timed by the host clock.
  void markGap();
  // End of the stream: a partial last line is parsed (as the file reader does); a held single row
  // without a second to give its interval is dropped and reported.
  void finish(double host_time_s);

  const Counters& counters() const { return counters_; }
  const ProblemLog& problems() const { return problems_; }
  const ProblemLog& warnings() const { return warnings_; }
  // The column names in use (comma-joined) and where they came from: "operator", "device header",
  // "vectornav", or "" while unknown.
  std::string mapping() const;
  const std::string& mappingSource() const { return mapping_source_; }
  bool mappingChanged() {  // true once after the mapping was set or changed by a header
    const bool c = mapping_changed_;
    mapping_changed_ = false;
    return c;
  }

 private:
  void onLine(std::string_view line, bool unterminated, double host_time_s);
  void onTextLine(std::string_view t, bool unterminated, double host_time_s);
  void onSentence(std::string_view t, double host_time_s);
  void onRow(ImuSample& s, double host_time_s);
  void take(ImuSample& s, double host_time_s);  // accepts a row whose time passed the rules
  void deliver(ImuSample& s);
  bool rates() const;
  bool plausible(const ImuSample& s, double dt_s);  // counts and reports the line when not
  void bad(std::string reason, bool row_like);

  Options options_;
  std::optional<Eigen::Matrix3d> C_body_sensor_;
  std::string error_;
  TextLineParser parser_;
  std::vector<std::string> names_;
  std::string mapping_source_;
  bool mapping_changed_ = false;
  RowSequencer sequencer_;
  std::deque<ImuSample> ready_;
  std::string partial_;
  bool overlong_ = false;
  bool held_ = false;
  ImuSample held_row_;
  struct Jumped {
    ImuSample s;
    double host_s = 0.0;
    std::uint64_t line = 0, offset = 0;
  };
  bool jump_held_ = false;  // a row that jumped ahead, until the next row tells a bad stamp from a gap
  Jumped jumped_;
  std::uint64_t row_index_ = 0;  // count timing
  std::size_t prev_last_field_len_ = 0;  // the truncated-last-line rule at finish()
  bool gap_pending_ = false;
  double last_row_host_s_ = 0.0;
  bool have_row_host_ = false;
  double time_offset_s_ = 0.0;  // device clock re-basing after a restart
  std::uint64_t line_number_ = 0, line_offset_ = 0;
  Counters counters_;
  ProblemLog problems_, warnings_;
};

}  // namespace sd
