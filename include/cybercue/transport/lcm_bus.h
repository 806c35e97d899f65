#pragma once
// LCM adapters. One LcmBus wraps one lcm::LCM instance (memq:// for in-process
// tests, udpm:// between processes). LCM's C core is thread-safe, so one
// thread may Handle() while another publishes. None of this runs in the tick:
// the host publishes from its writer thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cybercue/transport/messages.h"

namespace cybercue::transport {

// Where a host's live stick comes from: CYBERCUE_STICK over LCM (LcmBus) or
// rt/cybercue/stick over Fast DDS with DDS Security (dds_stick.h). The
// handler gets the decoded sample (nullptr if undecodable) and its LCM
// encoding for the host's log; Handle() dispatches (or waits) up to
// timeout_ms and returns <0 on a fatal error.
class StickInput {
 public:
  using StickHandler = std::function<void(const StickMsg* m, const void* data, int size)>;
  virtual ~StickInput() = default;
  virtual void SubscribeStick(StickHandler h) = 0;
  virtual int Handle(int timeout_ms) = 0;
};

class LcmBus final : public StickInput {
 public:
  // Throws InputError "<flag> <url>: ..." when LCM cannot open the URL.
  explicit LcmBus(const std::string& url, const std::string& flag = "--lcm-url");
  ~LcmBus();
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

  // Return 0 on success (LCM's convention), negative on error.
  int Publish(const StickMsg& m);
  int Publish(const StateMsg& m);
  int Publish(const SetpointsMsg& m);
  int Publish(const TimingMsg& m);
  int Publish(const SessionMsg& m);    // on CYBERCUE_SESSION
  int Publish(const StickInfoMsg& m);  // on CYBERCUE_STICK_INFO
  // Publishes already-encoded bytes.
  int PublishRaw(const char* channel, const void* data, int size);

  // Called on the Handle() thread for each CYBERCUE_STICK message: the
  // decoded message (or nullptr if undecodable) and its raw bytes.
  void SubscribeStick(StickHandler h) override;
  // Subscribes to the host's outputs (tests, tools).
  void SubscribeState(std::function<void(const StateMsg&)> h);
  void SubscribeSetpoints(std::function<void(const SetpointsMsg&)> h);
  void SubscribeTiming(std::function<void(const TimingMsg&)> h);
  // The session's messages for the pilot station (cybercue cockpit).
  void SubscribeSession(std::function<void(const SessionMsg&)> h);
  // Who publishes the stick (cybercue session records it per run).
  void SubscribeStickInfo(std::function<void(const StickInfoMsg&)> h);
  // aircraft_motion_t on CYBERCUE_AIRCRAFT_MOTION, raw (transport/motion_source.h decodes).
  void SubscribeAircraftMotion(std::function<void(const void* data, int size)> h);
  // True when nothing published here can leave this process or file
  // (memq://, file://): no platform can be listening.
  bool is_private() const { return private_; }
  // A descriptor that becomes readable when a message waits (for poll()).
  int Fileno();
  // >0 handled a message, 0 timeout, <0 error (lcm::LCM::handleTimeout).
  int Handle(int timeout_ms) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool private_ = false;
};

// Fixed-size encoders, for the log writer. Each returns the encoded size or
// -1 if buf is too small. kMaxEncoded bytes always suffice.
inline constexpr int kMaxEncoded = 256;
int Encode(const StickMsg& m, void* buf, int size);
int Encode(const StateMsg& m, void* buf, int size);
int Encode(const SetpointsMsg& m, void* buf, int size);
int Encode(const TimingMsg& m, void* buf, int size);
int Encode(const SessionMsg& m, void* buf, int size);  // text cut at kSessionTextMax
bool Decode(const void* buf, int size, StickMsg& m);
bool Decode(const void* buf, int size, StateMsg& m);
bool Decode(const void* buf, int size, SetpointsMsg& m);
bool Decode(const void* buf, int size, TimingMsg& m);
bool Decode(const void* buf, int size, SessionMsg& m);
bool Decode(const void* buf, int size, StickInfoMsg& m);

// An LCM event log (lcm::LogFile format: what lcm-logger writes and
// lcm-logplayer and LCM's Python EventLog read).
class LcmLogWriter {
 public:
  // Throws InputError "--log <path>: ..." when the file cannot be created.
  explicit LcmLogWriter(const std::string& path);
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;
  void Write(const char* channel, int64_t utime, const void* data, int size);
  // fflush + fdatasync-free: hands the buffered events to the kernel, which
  // keeps them across a kill -9 of this process.
  void Flush();
  int64_t events() const { return events_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int64_t events_ = 0;
};

struct LogEvent {
  int64_t eventnum = 0;
  int64_t utime = 0;
  std::string channel;
  std::vector<uint8_t> data;
};
// Reads a whole event log; throws InputError naming the file if it cannot be
// opened. A truncated last event (kill -9 mid-write) ends the read quietly.
std::vector<LogEvent> ReadLcmLog(const std::string& path);

}  // namespace cybercue::transport
