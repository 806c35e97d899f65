#pragma once
// The pilot station's stick reader: a thread of its own that polls the
// joystick the profile names (SDL2) on absolute CLOCK_MONOTONIC deadlines --
// 2 kHz by default, at least 500 Hz, above the 125-1000 Hz at which USB HID
// sticks report -- maps the axis through the profile to u (degrees) and hands
// a transport::StickMsg to a callback (the cockpit publishes it on
// CYBERCUE_STICK with LcmBus::Publish):
//   - on every poll that sees a new raw value, a plug or an unplug (an
//     "event"), and at least every heartbeat (5 ms) otherwise -- faster than
//     the host's 100 Hz tick;
//   - utime = sender time (us since the Unix epoch) of the poll;
//   - seq = 0, 1, 2, ... one per message of this stream;
//   - publisher_id = ProcessPublisherId() (random, nonzero, once per process);
//   - session_nonce = random and nonzero, drawn at each Start();
//   - flags = stick_flags::kInvalid and u = 0 while no device is behind the
//     sample (unplugged, or the axis vanished); the host fades u to 0 as it does
//     for a stale stick.
// Hot-plug: when the device goes away (SDL_JoystickGetAttached false) the
// reader closes it, publishes invalid samples and scans SDL's device list on
// every poll; the first device matching the profile again (same name
// substring or GUID, with the profile's axis) is reopened and valid samples
// resume. status() tells the display which of the two it is.
//
// Runs in the tick (the reader's poll, per sample): no allocation, no locks
// of its own. Per-sample path (one poll): SDL_JoystickUpdate, SDL_JoystickGetAxis,
// MapAxis, the callback, one Histogram::Record. This code allocates nothing
// and takes no lock of its own there (counters are relaxed atomics). SDL takes
// its joystick mutex inside SDL_JoystickUpdate, uncontended because this
// thread is the only joystick updater (see SdlJoystickSubsystem). Opening a
// replugged device allocates and updates the status strings under a mutex:
// that happens once per plug, not per sample. The callback's own cost (an LCM
// UDP send) is part of the measured latency.
//
// Timing: "stick event -> publish" = from the start of the poll that saw the
// event to the return of the callback, in an rt::Histogram (TimingJsonMember()
// gives the cockpit's `"stick_event_to_publish_us": {p50, p99, max, count}`).
// A change waits up to one poll period in the device before a poll sees it;
// bench/stick_bench.cpp measures that end-to-end figure too (docs/stick.md).
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cybercue/rt/timing_stats.h"
#include "cybercue/stick/stick_device.h"
#include "cybercue/stick/stick_profile.h"
#include "cybercue/transport/messages.h"

namespace cybercue::stick {

// Random 64-bit id of this process's stick stream(s), drawn once, nonzero.
int64_t ProcessPublisherId();

struct StickReaderOptions {
  int64_t poll_period_ns = 500'000;  // (0, 2 ms]: at least 500 Hz
  int64_t heartbeat_ns = 5'000'000;  // (0, 10 ms]: a message at least this often
  int fifo_priority = 0;             // > 0: SCHED_FIFO priority for the thread (warning if refused)
};

enum class StickState : int32_t {
  kStopped = 0,    // Start() not called yet, or Stop()ped
  kConnected = 1,  // a matching device is open: valid samples
  kUnplugged = 2,  // the device went away: invalid samples until it returns
};

struct StickStatus {
  StickState state = StickState::kStopped;
  std::string device_name;  // the device open now, or the last one (unplugged)
  std::string guid;
  int64_t polls = 0;              // polls done
  int64_t skipped_deadlines = 0;  // poll deadlines dropped after an overrun
  // The poll grid: CLOCK_MONOTONIC deadlines of the first and the latest poll.
  // Every deadline in between was either polled or counted as skipped, so
  // last - first == (polls + skipped_deadlines - 1) * poll period.
  int64_t first_deadline_ns = 0, last_deadline_ns = 0;
  int64_t published = 0;          // messages handed to the callback (= next seq)
  int64_t invalid_published = 0;  // of which with kInvalid
  int64_t events = 0;             // value changes, plugs and unplugs
  int64_t unplugs = 0, replugs = 0;
  int raw = 0;         // last raw axis value
  double u_deg = 0.0;  // last published u
  // One line for the display and console: "stick 'Name': connected (axis 0, u +1.23 deg)",
  // "stick 'Name': UNPLUGGED -- plug it back in", "stick: stopped".
  std::string Text() const;
};

class StickReader {
 public:
  // Called on the reader thread for every message; must not throw (the
  // thread would terminate the process) and should not block: its time is
  // inside the measured latency and delays the next poll.
  using Publish = std::function<void(const transport::StickMsg&)>;

  // Validates options (InputError); initialises SDL's joystick subsystem.
  StickReader(StickProfile profile, Publish publish, StickReaderOptions options = {});
  ~StickReader();  // Stop()
  StickReader(const StickReader&) = delete;
  StickReader& operator=(const StickReader&) = delete;

  // Opens the device the profile names and starts the thread. No matching
  // device: InputError "<profile>: key 'device': no joystick matches '<d>';
  // SDL sees 2: 'A' (GUID ...), ..." (or "...; SDL sees no joystick"); the
  // axis missing on it: InputError naming key 'axis'. Returns warnings (one
  // line each: a refused SCHED_FIFO). Draws a new session_nonce and restarts
  // seq at 0 on every call.
  std::vector<std::string> Start();
  // Joins the thread and closes the device. Idempotent.
  void Stop();
  bool running() const noexcept { return running_.load(std::memory_order_acquire); }

  StickStatus status() const;
  const StickProfile& profile() const noexcept { return profile_; }
  int64_t publisher_id() const noexcept { return publisher_id_; }
  int64_t session_nonce() const noexcept { return nonce_.load(std::memory_order_relaxed); }
  // Read these two after Stop() (the thread writes the histogram).
  const rt::Histogram& event_to_publish() const noexcept { return event_to_publish_; }
  // `"stick_event_to_publish_us": {"p50": .., "p99": .., "max": .., "count": ..}`
  std::string TimingJsonMember() const;

 private:
  void Run(SDL_Joystick* j);
  SDL_Joystick* OpenMatching(int index);  // nullptr when the axis is missing
  void SetStatusDevice(StickState s, SDL_Joystick* j);

  StickProfile profile_;
  Publish publish_;
  StickReaderOptions opt_;
  SdlJoystickSubsystem sdl_;
  bool device_is_guid_ = false;
  int64_t publisher_id_ = 0;
  std::atomic<int64_t> nonce_{0};
  std::thread thread_;
  std::atomic<bool> stop_{false}, running_{false};
  // Status: counters as relaxed atomics (per sample), strings under mu_ (per plug).
  std::atomic<int32_t> state_{static_cast<int32_t>(StickState::kStopped)};
  std::atomic<int64_t> first_deadline_{0}, last_deadline_{0};
  std::atomic<int64_t> polls_{0}, skipped_{0}, published_{0}, invalid_{0}, events_{0}, unplugs_{0}, replugs_{0};
  std::atomic<int> raw_{0};
  std::atomic<double> u_deg_{0.0};
  mutable std::mutex mu_;
  std::string name_, guid_;
  rt::Histogram event_to_publish_;
};

}  // namespace cybercue::stick
