// strapdown emulate: a Crossbow DMU on a pseudo-terminal, fed from any supported IMU file (or, with
// --protocol text | vectornav, a line-streaming device on a pty or UDP: emulate_text.hpp). Prints the
// device path (first line of stdout), answers commands (core/io/dmu_device.hpp) and streams packets
// at the pace the baud rate allows (18 bytes x 10 bits / baud) or the file's own rate, whichever is
// slower.

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <ostream>
#include <thread>

#include "app/cli/args.hpp"
#include "app/cli/commands.hpp"
#include "app/cli/emulate_text.hpp"
#include "app/cli/input_options.hpp"
#include "core/io/dmu_device.hpp"
#include "core/io/dmu_writer.hpp"
#include "core/io/reader_factory.hpp"

namespace sd::cli {

namespace {
const char* kHelp = R"(usage: strapdown emulate --input FILE [options]

Pretends to be an IMU on a pseudo-terminal (prints the device path on the first line of stdout) or,
for the text protocols, sending to a UDP port. --protocol dmu (default): a Crossbow IMU300CC that
answers R/r/c/a/P/C/G/S/v like the unit and, in continuous mode, streams 18-byte scaled-sensor
packets. --protocol text: a header line and one line of numbers per sample (time_s, rad/s, m/s^2, C).
--protocol vectornav: $VNIMU sentences with their checksum (magnetic field and pressure sent as 0).
All made from the input file's samples, at its pace. Runs until interrupted (Ctrl-C), the input ends
(without --loop) or --max-seconds pass.

options:
  --input FILE         samples to send (any input format)
  --protocol P         dmu (default), text or vectornav
  --udp [HOST:]PORT    text, vectornav: send each line as a datagram to HOST (default 127.0.0.1)
                       instead of opening a pseudo-terminal
  --no-header          text: send no header line (the receiver needs --columns)
  --line-end E         text, vectornav: lf (text default), crlf (vectornav default) or cr
  --garbage-every N    after every Nth line send a line of non-UTF-8 noise (tests)
  --cut-every N        send every Nth line cut in half (tests)
  --start-after S      text, vectornav: stay silent S seconds before the first line (a booting device)
  --baud N             link speed that paces the packets (default 38400: at most 213 packets/s)
  --loop               start the file again at its end (device time keeps counting)
  --link PATH          also create a symlink PATH -> the device (removed at exit)
  --max-seconds S      stop after S seconds
)";

const char* kExamples = R"(
examples:
  strapdown emulate --input meter_x_1_back.txt --loop
  strapdown emulate --input run.dmu --format dmu --link /tmp/imu0 --baud 38400
  strapdown emulate --input walk.csv --protocol text --link /tmp/imu-text --baud 115200
  strapdown emulate --input walk.csv --protocol vectornav --udp 5005 --loop

exit codes: 0 done (input ended, --max-seconds or Ctrl-C), 1 unreadable input, 2 usage error,
3 no pseudo-terminal could be created (a failed --link is only reported).
)";

std::atomic<bool> g_stop{false};
extern "C" void onStopSignal(int) { g_stop = true; }

// The input as an endless (with --loop) sequence of packets with their intervals.
class PacketFeed {
 public:
  PacketFeed(std::string path, ReaderOptions ro, bool loop, DmuEncoding enc)
      : path_(std::move(path)), ro_(std::move(ro)), loop_(loop), enc_(enc) {}
  bool open(std::string& error) {
    reader_ = openReader(path_, ro_, error);
    return reader_ != nullptr;
  }
  bool next(dmu::RawPacket& r) {
    ImuSample s;
    if (!reader_->next(s)) {
      if (!loop_ || samples_ == 0) return false;
      std::string error;
      if (!open(error) || !reader_->next(s)) return false;
      offset_s_ = device_time_s_;  // the loop continues the device's clock
      first_ = true;
    }
    if (first_) {
      start_s_ = s.time_s - s.dt_s;
      first_ = false;
    }
    device_time_s_ = offset_s_ + (s.time_s - start_s_);
    last_dt_s_ = s.dt_s;
    r = packetFromSample(s, enc_);
    r.timer = static_cast<std::uint16_t>(dmuTimerAt(device_time_s_));
    ++samples_;
    return true;
  }
  double lastInterval() const { return last_dt_s_; }
  std::uint64_t samples() const { return samples_; }

 private:
  std::string path_;
  ReaderOptions ro_;
  bool loop_;
  DmuEncoding enc_;
  std::unique_ptr<SampleReader> reader_;
  bool first_ = true;
  double start_s_ = 0, offset_s_ = 0, device_time_s_ = 0, last_dt_s_ = 0;
  std::uint64_t samples_ = 0;
};

speed_t speedFor(long baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return B38400;
  }
}

// Writes what the pty takes now; a host that does not read loses bytes, as on a real serial line.
void sendBytes(int fd, const std::uint8_t* data, std::size_t n, std::uint64_t& dropped) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w <= 0) {
      dropped += n;
      return;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

// --protocol text | vectornav (emulate_text.hpp).
int runTextEmulator(const Args& args, const std::string& protocol, Io io) {
  const std::string input = args.required("input");
  emulate_text::Options o;
  o.vectornav = protocol == "vectornav";
  o.header = !args.flag("no-header");
  o.loop = args.flag("loop");
  o.max_seconds = args.number("max-seconds", 0.0);
  o.start_after_s = args.number("start-after", 0.0);
  o.garbage_every = args.integer("garbage-every", 0);
  o.cut_every = args.integer("cut-every", 0);
  if (o.garbage_every < 0 || o.cut_every < 0) throw UsageError("--garbage-every, --cut-every: must be positive");
  if (const auto e = args.value("line-end")) {
    if (*e == "lf") o.line_end = "\n";
    else if (*e == "crlf") o.line_end = "\r\n";
    else if (*e == "cr") o.line_end = "\r";
    else throw UsageError("--line-end: expected lf, crlf or cr, got '" + *e + "'");
  }
  const long baud = args.integer("baud", 115200);
  if (baud < 300) throw UsageError("--baud: must be at least 300");
  const ReaderOptions ro = readerOptionsFrom(args);
  std::string error;
  if (!openReader(input, ro, error)) {
    io.err << "strapdown emulate: " << error << '\n';
    return kExitInput;
  }
  g_stop = false;
  struct sigaction sa {}, old_int{}, old_term{};
  sa.sa_handler = onStopSignal;
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  emulate_text::Stats st;
  int rc = 0;
  int master = -1, slave = -1, sock = -1;
  std::optional<std::string> link;
  if (const auto udp = args.value("udp")) {
    std::string host = "127.0.0.1", port = *udp;
    if (const auto colon = udp->rfind(':'); colon != std::string::npos) {
      host = udp->substr(0, colon);
      port = udp->substr(colon + 1);
    }
    sockaddr_in to{};
    to.sin_family = AF_INET;
    char* end = nullptr;
    const long p = std::strtol(port.c_str(), &end, 10);
    if (*end != 0 || p < 1 || p > 65535 || ::inet_pton(AF_INET, host.c_str(), &to.sin_addr) != 1) {
      throw UsageError("--udp: expected [IPV4:]PORT, got '" + *udp + "'");
    }
    to.sin_port = htons(static_cast<std::uint16_t>(p));
    sock = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (sock < 0) {
      io.err << "strapdown emulate: cannot create a UDP socket: " << std::strerror(errno) << '\n';
      return kExitDevice;
    }
    io.out << "udp:" << host << ':' << p << std::endl;
    rc = emulate_text::run(input, ro, o, g_stop, [&](const std::string& b) {
      return ::sendto(sock, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
             static_cast<ssize_t>(b.size());
    }, st, error);
  } else {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    char slave_name[256] = {};
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
        ::ptsname_r(master, slave_name, sizeof slave_name) != 0) {
      io.err << "strapdown emulate: cannot create a pseudo-terminal: " << std::strerror(errno) << '\n';
      if (master >= 0) ::close(master);
      return kExitDevice;
    }
    slave = ::open(slave_name, O_RDWR | O_NOCTTY);  // held open in raw mode: bytes pass unchanged
    termios tio{};
    if (slave >= 0 && ::tcgetattr(slave, &tio) == 0) {
      ::cfmakeraw(&tio);
      ::cfsetispeed(&tio, speedFor(baud));
      ::cfsetospeed(&tio, speedFor(baud));
      ::tcsetattr(slave, TCSANOW, &tio);
    }
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    link = args.value("link");
    if (link) {
      ::unlink(link->c_str());
      if (::symlink(slave_name, link->c_str()) != 0) {
        io.err << "strapdown emulate: cannot create link " << *link << ": " << std::strerror(errno) << '\n';
      }
    }
    io.out << slave_name << std::endl;
    o.wire_byte_s = 10.0 / static_cast<double>(baud);
    rc = emulate_text::run(input, ro, o, g_stop, [&](const std::string& b) {
      std::uint8_t sink[256];
      while (::read(master, sink, sizeof sink) > 0) {
      }  // what the host sends is not for this device
      std::uint64_t dropped = 0;
      sendBytes(master, reinterpret_cast<const std::uint8_t*>(b.data()), b.size(), dropped);
      return dropped == 0;
    }, st, error);
    for (int i = 0; !g_stop && i < 25; ++i) ::usleep(20000);  // let the host read the last lines
  }
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  if (link) ::unlink(link->c_str());
  if (slave >= 0) ::close(slave);
  if (master >= 0) ::close(master);
  if (sock >= 0) ::close(sock);
  if (rc != 0) {
    io.err << "strapdown emulate: " << error << '\n';
    return kExitInput;
  }
  io.err << "strapdown emulate: " << st.lines << " lines streamed (" << st.garbage << " garbage, " << st.cut
         << " cut), " << st.samples << " samples read"
         << (st.dropped_bytes ? ", " + std::to_string(st.dropped_bytes) + " bytes dropped (host not reading)"
                              : std::string())
         << '\n';
  return kExitOk;
}

int runEmulate(const std::vector<std::string>& argv, Io io) {
  const Args args(argv,
                  withInputOptions({"input", "baud", "link", "max-seconds", "protocol", "udp", "line-end",
                                    "garbage-every", "cut-every", "start-after"}),
                  {"help", "loop", "no-header"});
  if (args.flag("help")) {
    io.out << kHelp << '\n' << kInputOptionsHelp << kExamples;
    return kExitOk;
  }
  if (!args.positional().empty()) throw UsageError("unexpected argument '" + args.positional()[0] + "' (use --input)");
  const std::string protocol = args.value("protocol").value_or("dmu");
  if (protocol == "text" || protocol == "vectornav") return runTextEmulator(args, protocol, io);
  if (protocol != "dmu") throw UsageError("--protocol: expected dmu, text or vectornav, got '" + protocol + "'");
  for (const char* o : {"udp", "line-end", "garbage-every", "cut-every", "start-after"}) {
    if (args.has(o)) throw UsageError(std::string("--") + o + ": for --protocol text or vectornav only");
  }
  const std::string input = args.required("input");
  const long baud = args.integer("baud", 38400);
  if (baud < 300) throw UsageError("--baud: must be at least 300");
  const double max_seconds = args.number("max-seconds", 0.0);
  const ReaderOptions ro = readerOptionsFrom(args);
  DmuEncoding enc;
  enc.rate_range_deg_s = ro.rate_range_deg_s;
  enc.accel_range_g = ro.accel_range_g;
  enc.g_m_s2 = ro.g_m_s2;
  enc.negate_accel = accelNegated(ro.accel_sign, true);
  PacketFeed feed(input, ro, args.flag("loop"), enc);
  std::string error;
  if (!feed.open(error)) {
    io.err << "strapdown emulate: " << error << '\n';
    return kExitInput;
  }

  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  char slave_name[256] = {};
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0 ||
      ::ptsname_r(master, slave_name, sizeof slave_name) != 0) {
    io.err << "strapdown emulate: cannot create a pseudo-terminal: " << std::strerror(errno) << '\n';
    if (master >= 0) ::close(master);
    return kExitDevice;
  }
  // Hold the slave open in raw mode, so the host gets bytes unchanged (no echo, no line editing) and
  // the master never sees a hang-up when the host closes and reopens the port.
  const int slave = ::open(slave_name, O_RDWR | O_NOCTTY);
  termios tio{};
  if (slave >= 0 && ::tcgetattr(slave, &tio) == 0) {
    ::cfmakeraw(&tio);
    ::cfsetispeed(&tio, speedFor(baud));
    ::cfsetospeed(&tio, speedFor(baud));
    ::tcsetattr(slave, TCSANOW, &tio);
  }
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  const auto link = args.value("link");
  if (link) {
    ::unlink(link->c_str());
    if (::symlink(slave_name, link->c_str()) != 0) {
      io.err << "strapdown emulate: cannot create link " << *link << ": " << std::strerror(errno) << '\n';
    }
  }
  io.out << slave_name << std::endl;

  g_stop = false;
  struct sigaction sa {}, old_int{}, old_term{};
  sa.sa_handler = onStopSignal;
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);

  DmuDevice device(DmuDevice::Options{}, [&](dmu::RawPacket& r) { return feed.next(r); });
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_due = start;
  const double wire_s = dmu::packetWireTime_s(static_cast<double>(baud));
  std::uint64_t sent = 0, dropped = 0;
  bool was_streaming = false;
  std::uint8_t buf[256];
  while (!g_stop && !device.exhausted()) {
    const auto now = Clock::now();
    if (max_seconds > 0 && now - start >= std::chrono::duration<double>(max_seconds)) break;
    const auto wait_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
        device.streaming() ? std::max(next_due - now, Clock::duration::zero())
                           : Clock::duration(std::chrono::milliseconds(20)));
    timespec ts{static_cast<time_t>(wait_ns.count() / 1000000000), static_cast<long>(wait_ns.count() % 1000000000)};
    pollfd pfd{master, POLLIN, 0};
    if (::ppoll(&pfd, 1, &ts, nullptr) > 0 && (pfd.revents & POLLIN)) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) {
        const auto reply = device.receive(buf, static_cast<std::size_t>(n));
        sendBytes(master, reply.data(), reply.size(), dropped);
      }
    }
    if (device.streaming() && !was_streaming) next_due = Clock::now();
    was_streaming = device.streaming();
    if (device.streaming() && Clock::now() >= next_due) {
      std::array<std::uint8_t, dmu::kPacketSize> p;
      if (device.nextStreamPacket(p)) {
        sendBytes(master, p.data(), p.size(), dropped);
        ++sent;
        const double period_s = std::max(wire_s, feed.lastInterval());
        next_due += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
        if (Clock::now() - next_due > std::chrono::seconds(1)) next_due = Clock::now();  // no burst after a stall
      }
    }
  }
  // At the end of the input, give the host time to read the last packets before the device goes away.
  for (int i = 0; device.exhausted() && !g_stop && i < 25; ++i) ::usleep(20000);
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  if (link) ::unlink(link->c_str());
  if (slave >= 0) ::close(slave);
  ::close(master);
  io.err << "strapdown emulate: " << sent << " packets streamed, " << feed.samples() << " samples read"
         << (dropped ? ", " + std::to_string(dropped) + " bytes dropped (host not reading)" : std::string()) << '\n';
  return kExitOk;
}

}  // namespace

STRAPDOWN_COMMAND("emulate", "pretend to be an IMU (Crossbow DMU, text lines, VectorNav) on a pty or UDP, fed from a file",
                  runEmulate);

}  // namespace sd::cli
