#include "core/io/input_problem.hpp"

#include <cctype>

namespace sd {

std::string InputProblem::message() const {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + reason;
  return file + ": byte " + std::to_string(byte_offset) + ": " + reason;
}

std::string problemKind(const std::string& reason) {
  std::string_view r = reason;
  std::string prefix;
  if (r.rfind("column ", 0) == 0) {
    const auto colon = r.find(": ");
    if (colon != std::string_view::npos) {
      prefix = "column: ";
      r.remove_prefix(colon + 2);
    }
  }
  std::size_t end = 0;
  while (end < r.size() && !std::isdigit(static_cast<unsigned char>(r[end])) && r[end] != '\'' && r[end] != '"' &&
         r[end] != '(')
    ++end;
  while (end > 0 && (r[end - 1] == ' ' || r[end - 1] == ':' || r[end - 1] == '-')) --end;
  std::string kind = prefix + std::string(r.substr(0, end));
  if (kind.size() > 60) kind.resize(60);  // a hostile reason must not make a 10 MB kind
  return kind.empty() ? "other" : kind;
}

void ProblemLog::add(InputProblem p) {
  ++count_;
  ++kinds_[problemKind(p.reason)];
  if (kept_.size() < keep_) kept_.push_back(std::move(p));
}

std::vector<std::string> summarise(const ProblemLog& log, std::size_t max_full) {
  std::vector<std::string> out;
  std::map<std::string, std::uint64_t> shown;
  for (std::size_t i = 0; i < log.kept().size() && i < max_full; ++i) {
    out.push_back(log.kept()[i].message());
    ++shown[problemKind(log.kept()[i].reason)];
  }
  for (const auto& [kind, n] : log.kinds()) {
    const std::uint64_t seen = shown.count(kind) ? shown[kind] : 0;
    if (n > seen)
      out.push_back("... " + std::to_string(n - seen) + " more of '" + kind + "' (" + std::to_string(n) + " in all)");
  }
  return out;
}

}  // namespace sd
