#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "app/cli/commands.hpp"

int main(int argc, char** argv) {
  std::ios::sync_with_stdio(false);
  int rc = sd::cli::run(std::vector<std::string>(argv + 1, argv + argc), {std::cout, std::cerr});
  // A report nobody received is not a success: stdout full (/dev/full), closed or on a broken pipe.
  // Both buffers: the commands print through std::cout, the writers of "-" through C stdio.
  errno = 0;
  std::cout.flush();
  int error = std::cout ? 0 : errno;
  errno = 0;
  if ((std::fflush(stdout) != 0 || std::ferror(stdout)) && error == 0) error = errno ? errno : EIO;
  if (std::cout && error == 0) return rc;
  if (rc == 0) {
    std::cerr << "strapdown: stdout: write failed: " << std::strerror(error ? error : EIO) << '\n';
    rc = 1;
  }
  return rc;
}
