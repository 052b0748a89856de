#pragma once
// Every sample a reader gives, for the reader suites.

#include <vector>

#include "core/io/sample_reader.hpp"

namespace sd::test {

inline std::vector<ImuSample> readAll(SampleReader& r) {
  std::vector<ImuSample> out;
  ImuSample s;
  while (r.next(s)) out.push_back(s);
  return out;
}

}  // namespace sd::test
