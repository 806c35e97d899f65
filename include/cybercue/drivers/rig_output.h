#pragma once
// Serial and UDP rig outputs: the tick pushes its legs and pose; a sender
// thread writes one template frame (rig_template.h) every 1 / rate_hz s,
// resampling the tick's samples linearly, one tick behind (at 1 kHz the ESP32
// style gets ten frames per 100 Hz tick, each interpolated).
//   serial: termios directly (raw 8N1, no flow control, the URL's or the
//           template's baud; rates without a B-constant through termios2).
//   udp:    one datagram per frame to ADDR:PORT.
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "cybercue/drivers/platform_url.h"
#include "cybercue/drivers/rig_template.h"
#include "cybercue/rt/spsc_queue.h"

namespace cybercue::drivers {

struct RigSample {
  int64_t t_ns = 0;                     // CLOCK_MONOTONIC of the tick
  double legs[6] = {0, 0, 0, 0, 0, 0};  // m
  double pose[6] = {0, 0, 0, 0, 0, 0};  // m, rad
};

// Opens a serial device raw at `baud` (InputError naming the device).
int OpenSerial(const std::string& device, int baud);

class RigOutput {
 public:
  // Loads the template and opens the device or socket; InputError on failure.
  RigOutput(const PlatformUrl& url, const platform::PlatformConfig& platform, double tick_dt);
  ~RigOutput();
  RigOutput(const RigOutput&) = delete;
  RigOutput& operator=(const RigOutput&) = delete;
  void Start();
  void Stop();
  // Runs in the tick: no allocation, no locks, no blocking.
  bool Push(const RigSample& s) noexcept { return samples_.Push(s); }
  const RigTemplate& tmpl() const { return t_; }
  int64_t frames() const { return frames_.load(); }
  int64_t write_errors() const { return errors_.load(); }
  // The sender thread (after Start), for its scheduling.
  unsigned long native_handle() { return thread_.native_handle(); }

 private:
  void Run();
  RigTemplate t_;
  bool udp_ = false;
  int fd_ = -1;
  double tick_dt_;
  rt::SpscQueue<RigSample> samples_{64};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::atomic<int64_t> frames_{0}, errors_{0};
};

}  // namespace cybercue::drivers
