#pragma once
// Who publishes the stick: the stick_info_t messages (msg/stick_info_t.lcm) a
// stick publisher sends on CYBERCUE_STICK_INFO beside its samples, so that
// `cybercue session` can record, per run, which program, device and profile
// produced u -- and refuse a generated stick in a human session.
//   - the cockpit: source kDevice, the open device's SDL name and GUID, the
//     profile file and its FNV-1a-64 hash (CockpitStickInfo);
//   - `cybercue stick`: source kSynthetic, what generates the samples, and
//     every sample carries stick_flags::kSynthetic (SyntheticStickInfo).
// StickInfoBeacon sends one at 2 Hz, and at once when the message changes
// (a plug, an unplug), from a thread of its own: never in the stick's poll.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "cybercue/transport/messages.h"

namespace cybercue::stick {

class StickReader;

// "fnv1a64:<16 hex digits>": 64-bit FNV-1a of the file's bytes (the hash the
// session manifest records for its inputs); InputError if it cannot be read.
std::string ProfileHash(const std::string& file);

// "cybercue <program> <version>".
std::string PublisherName(const std::string& program);

// The cockpit's stick: its reader's device (connected or last seen), the
// profile it was loaded from and that file's hash. profile_hash is passed in
// (computed once, when the profile is loaded). Takes the reader's status
// mutex: not for the poll.
transport::StickInfoMsg CockpitStickInfo(const StickReader& r, const std::string& profile_hash);

// A generated stick (`cybercue stick`): description says what generates it.
transport::StickInfoMsg SyntheticStickInfo(int64_t publisher_id, int64_t session_nonce, const std::string& description);

// Sends make() through send() at 2 Hz (period_ms), and within poll_ms when
// the content changes, from its own thread; the first at once. make() and
// send() run on that thread and must not throw.
class StickInfoBeacon {
 public:
  using Make = std::function<transport::StickInfoMsg()>;
  using Send = std::function<void(const transport::StickInfoMsg&)>;
  StickInfoBeacon(Make make, Send send, int period_ms = 500, int poll_ms = 50);
  ~StickInfoBeacon();  // stops and joins
  StickInfoBeacon(const StickInfoBeacon&) = delete;
  StickInfoBeacon& operator=(const StickInfoBeacon&) = delete;
  int64_t sent() const noexcept { return sent_.load(std::memory_order_relaxed); }

 private:
  void Loop();
  Make make_;
  Send send_;
  int period_ms_, poll_ms_;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::atomic<int64_t> sent_{0};
  std::thread thread_;
};

}  // namespace cybercue::stick
