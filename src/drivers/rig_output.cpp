#include "cybercue/drivers/rig_output.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "cybercue/drivers/moog_driver.h"
#include "cybercue/error.h"

namespace cybercue::drivers {

// serial_baud.cpp: termios2 (BOTHER) for rates without a B-constant.
bool SetCustomBaud(int fd, int baud);

namespace {

speed_t BaudConstant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 2000000:
      return B2000000;
    default:
      return 0;
  }
}

}  // namespace

int OpenSerial(const std::string& device, int baud) {
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw InputError("serial://" + device + ": cannot open: " + std::strerror(errno));
  termios tio{};
  if (tcgetattr(fd, &tio) != 0) {
    const int e = errno;
    ::close(fd);
    throw InputError("serial://" + device + ": not a serial device: " + std::strerror(e));
  }
  cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS | CSTOPB | PARENB);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const speed_t b = BaudConstant(baud);
  if (b != 0) {
    cfsetispeed(&tio, b);
    cfsetospeed(&tio, b);
  }
  if (tcsetattr(fd, TCSANOW, &tio) != 0 || (b == 0 && !SetCustomBaud(fd, baud))) {
    const int e = errno;
    ::close(fd);
    throw InputError("serial://" + device + ": cannot set raw " + std::to_string(baud) + " baud: " + std::strerror(e));
  }
  return fd;
}

RigOutput::RigOutput(const PlatformUrl& url, const platform::PlatformConfig& platform, double tick_dt)
    : t_(LoadRigTemplate(url.format, platform)), tick_dt_(tick_dt) {
  if (url.kind == PlatformUrl::Kind::kSerial) {
    fd_ = OpenSerial(url.device, url.baud > 0 ? url.baud : t_.baud);
  } else if (url.kind == PlatformUrl::Kind::kUdp) {
    udp_ = true;
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0)
      throw InputError("--platform-out '" + url.text + "': cannot open a UDP socket: " + std::strerror(errno));
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_port = htons(url.port);
    inet_pton(AF_INET, url.addr.c_str(), &dst.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&dst), sizeof dst) != 0) {
      const int e = errno;
      ::close(fd_);
      throw InputError("--platform-out '" + url.text + "': cannot reach " + url.addr + ": " + std::strerror(e));
    }
  } else {
    throw InputError("--platform-out '" + url.text + "': not a serial:// or udp:// output");
  }
}

RigOutput::~RigOutput() {
  Stop();
  if (fd_ >= 0) ::close(fd_);
}

void RigOutput::Start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] { Run(); });
}

void RigOutput::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void RigOutput::Run() {
  const int64_t period = static_cast<int64_t>(std::llround(1e9 / t_.rate_hz));
  const int64_t delay = static_cast<int64_t>(std::llround(tick_dt_ * 1e9));
  RigSample prev, cur;
  bool have_prev = false, have_cur = false;
  uint8_t frame[4096];
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  while (!stop_.load(std::memory_order_relaxed)) {
    next.tv_nsec += period;
    while (next.tv_nsec >= 1000000000) {
      next.tv_nsec -= 1000000000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const int64_t now = MonotonicNs();
    if (now - (int64_t{next.tv_sec} * 1000000000 + next.tv_nsec) > 10 * period) {
      next.tv_sec = now / 1000000000;  // after a stall, do not burst
      next.tv_nsec = now % 1000000000;
    }
    RigSample s;
    while (samples_.Pop(s)) {
      prev = cur;
      have_prev = have_cur;
      cur = s;
      have_cur = true;
    }
    if (!have_cur) continue;
    RigSample out = cur;
    const int64_t ts = now - delay;
    if (have_prev && cur.t_ns > prev.t_ns && ts < cur.t_ns) {
      const double a =
          std::clamp(static_cast<double>(ts - prev.t_ns) / static_cast<double>(cur.t_ns - prev.t_ns), 0.0, 1.0);
      for (int i = 0; i < 6; ++i) {
        out.legs[i] = prev.legs[i] + a * (cur.legs[i] - prev.legs[i]);
        out.pose[i] = prev.pose[i] + a * (cur.pose[i] - prev.pose[i]);
      }
    }
    const size_t n = EncodeRigFrame(t_, out.legs, out.pose, frame, sizeof frame);
    const ssize_t w = udp_ ? ::send(fd_, frame, n, 0) : ::write(fd_, frame, n);
    if (w == static_cast<ssize_t>(n))
      frames_.fetch_add(1, std::memory_order_relaxed);
    else
      errors_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace cybercue::drivers
