#pragma once
// How bad input is reported: every rejected line or packet becomes an InputProblem naming the file,
// the line (text formats) or byte offset (binary formats) and the reason. A policy decides whether the
// reader skips and counts, or stops at the first problem.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sd {

enum class ErrorPolicy { SkipAndCount, StopAtFirst };

struct InputProblem {
  std::string file;
  std::uint64_t line = 0;         // 1-based; 0 when not line-oriented
  std::uint64_t byte_offset = 0;  // offset of the offending line or packet
  std::string reason;

  // "file:line: reason" or "file: byte N: reason".
  std::string message() const;
};

// The kind of a reason, for summaries: its words before the first number or quoted text, with a
// leading "column K: " kept as "column" ("duplicate time", "gap of", "column: non-finite value").
std::string problemKind(const std::string& reason);

// Collects problems, keeping the first `keep` in full and counting the rest, in all and per kind.
class ProblemLog {
 public:
  explicit ProblemLog(std::size_t keep = 1000) : keep_(keep) {}
  void add(InputProblem p);
  const std::vector<InputProblem>& kept() const { return kept_; }
  std::uint64_t count() const { return count_; }
  bool empty() const { return count_ == 0; }
  // Count per problemKind, over every problem added (not only the kept ones).
  const std::map<std::string, std::uint64_t>& kinds() const { return kinds_; }
  // Problems recorded under file `from` name `to` instead (a spooled stream: input_spool.hpp).
  void renameFile(const std::string& from, const std::string& to) {
    for (auto& p : kept_)
      if (p.file == from) p.file = to;
  }

 private:
  std::size_t keep_;
  std::vector<InputProblem> kept_;
  std::uint64_t count_ = 0;
  std::map<std::string, std::uint64_t> kinds_;
};

// A bounded report of a log: the first `max_full` messages in full, then one line per kind that had
// more, e.g. "... 193 more of 'duplicate time' (198 in all)". A real log (200 duplicate rows) must not
// flood a terminal, and every kind still shows with its count.
std::vector<std::string> summarise(const ProblemLog& log, std::size_t max_full = 10);

}  // namespace sd
