#include <cstdio>
#include <cstring>
#include <iostream>

#include "app/cli/commands.hpp"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  int rc = sd::cli::run(std::vector<std::string>(argv + 1, argv + argc), {std::cout, std::cerr});
  // A report nobody received is not a success: stdout full (/dev/full), closed or on a broken pipe.
  std::cout.flush();
  errno = 0;
  const bool c_ok = std::fflush(stdout) == 0 && !std::ferror(stdout);
  if ((!std::cout || !c_ok) && rc == 0) {
    std::cerr << "strapdown: stdout: write failed" << (errno ? std::string(": ") + std::strerror(errno) : "") << '\n';
    rc = 1;
  }
  return rc;
}
