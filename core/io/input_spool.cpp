#include "core/io/input_spool.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace sd {

bool spoolInput(const std::string& path, InputSpool& out, std::string& error) {
  out = InputSpool{path, nullptr};
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) return true;  // read in place
  const int in = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) return true;  // the reader says why it cannot open it
  const char* tmp = std::getenv("TMPDIR");
  std::string name = std::string(tmp && *tmp ? tmp : "/tmp") + "/strapdown-input-XXXXXX";
  const int fd = ::mkstemp(name.data());
  if (fd < 0) {
    error = path + ": cannot buffer the stream (" + std::strerror(errno) + ")";
    ::close(in);
    return false;
  }
  ::unlink(name.c_str());  // gone with the last descriptor, whatever happens
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      error = path + ": read failed (" + std::strerror(errno) + ")";
      ::close(in);
      ::close(fd);
      return false;
    }
    for (ssize_t done = 0; done < n;) {
      const ssize_t w = ::write(fd, buf + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        error = path + ": cannot buffer the stream (" + std::strerror(errno) + ")";
        ::close(in);
        ::close(fd);
        return false;
      }
      done += w;
    }
  }
  ::close(in);
  out.read_path = "/proc/self/fd/" + std::to_string(fd);
  out.keep_alive = std::shared_ptr<int>(new int(fd), [](int* p) {
    ::close(*p);
    delete p;
  });
  return true;
}

}  // namespace sd
