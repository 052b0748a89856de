#include "core/io/dmu_file_reader.hpp"

namespace sd {

namespace {
DmuDecoder::Options named(DmuDecoder::Options o, const std::string& path) {
  o.source_name = path;
  return o;
}
// Replays entries [seen, count) of `from` into `add` (entries past the log's keep limit are counted only).
template <typename Add>
void replay(const ProblemLog& from, std::uint64_t& seen, Add add) {
  for (; seen < from.count(); ++seen) {
    add(seen < from.kept().size() ? from.kept()[seen] : InputProblem{});
  }
}
}  // namespace

DmuFileReader::DmuFileReader(const std::string& path, DmuDecoder::Options options, ErrorPolicy policy)
    : file_(std::fopen(path.c_str(), "rb")),
      decoder_(named(options, path)),
      sign_check_(options.negate_accel, options.g_m_s2),
      chunk_(1u << 16) {
  source_name_ = path;
  policy_ = policy;
  if (!file_) failOpen("cannot open file");
}

DmuFileReader::~DmuFileReader() {
  if (file_) std::fclose(file_);
}

bool DmuFileReader::readChunk() {
  if (finished_ || !file_) return false;
  const std::size_t n = std::fread(chunk_.data(), 1, chunk_.size(), file_);
  if (n > 0) {
    decoder_.feed(chunk_.data(), n, 0.0);  // no host time in a recording: the device timer rules
  } else {
    decoder_.finish();
    finished_ = true;
  }
  collectProblems();
  return true;
}

void DmuFileReader::collectProblems() {
  constexpr auto kNone = std::numeric_limits<std::uint64_t>::max();
  replay(decoder_.problems(), problems_seen_, [&](const InputProblem& p) {
    if (policy_ == ErrorPolicy::StopAtFirst) {
      if (stop_offset_ != kNone) return;  // only the first problem under StopAtFirst
      stop_offset_ = p.byte_offset;
    }
    problems_.add(p);
  });
  replay(decoder_.notes(), notes_seen_, [&](const InputProblem& p) { warn(p); });
}

bool DmuFileReader::read(ImuSample& out) {
  if (stopped_on_error_) return false;
  for (;;) {
    if (decoder_.next(out)) {
      // Under StopAtFirst, samples after the first rejected byte are not delivered.
      if (decoder_.lastByteOffset() > stop_offset_) break;
      std::string warning;
      if (!sign_check_.done() && sign_check_.add(inBodyAxes(out), warning)) warn({source_name_, 0, decoder_.lastByteOffset(), warning});
      return true;
    }
    if (!readChunk()) break;
  }
  if (stop_offset_ != std::numeric_limits<std::uint64_t>::max()) stopped_on_error_ = true;
  return false;
}

}  // namespace sd
