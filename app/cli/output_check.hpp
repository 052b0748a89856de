#pragma once
// The one call every writing command makes before it reads anything: refuses an output that is an
// input, lies in a run folder, is given twice or cannot be created (core/io/output_file.hpp).
// Header-only so every cmd_<name>.cpp can use it without a CMake change.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "core/io/output_file.hpp"

namespace sd::cli {

// The outputs named by `options` (those given), as file outputs.
inline std::vector<OutputSpec> fileOutputs(const Args& args, const std::vector<std::string>& options) {
  std::vector<OutputSpec> out;
  for (const auto& o : options)
    if (const auto v = args.value(o)) out.push_back({"--" + o, *v, false});
  return out;
}

// -1 when every output may be written, else the exit code after printing "strapdown CMD: OPTION PATH: reason".
inline int refuseUnsafeOutputs(const std::string& cmd, const std::vector<std::string>& inputs,
                               const std::vector<OutputSpec>& outputs, Io io) {
  std::string error;
  if (checkOutputs(inputs, outputs, error)) return -1;
  io.err << "strapdown " << cmd << ": " << error << " (nothing written)\n";
  return kExitInput;
}

}  // namespace sd::cli
