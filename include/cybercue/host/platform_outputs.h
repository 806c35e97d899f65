#pragma once
// The host's platform outputs (`host --platform-out URL`, repeatable): the
// setpoints go to real motion bases beside LCM/DDS, and a Moog
// 6DOF2000E-class base's own state enters the host's state machine.
//
// Per tick (PlatformOutputs::Tick, called by RunHost once per tick with the
// setpoint it publishes; 100 Hz, dt = the task's):
//   moog6dof2000e://  take the newest feedback from the link, step the
//                     driver (drivers::MoogDriver) with the host's state as
//                     its request and the setpoint, hand its command to the
//                     link (60 Hz on its own thread);
//   serial://, udp:// hand legs and pose to the rig output's thread.
// The host's state machine reads:
//   ready()   every base reports ENGAGED: engaging -> running may happen
//             (the host holds neutral until then; no ENGAGED within
//             engage_timeout_s is platform_engage_timeout);
//   done(t)   every base parked (IDLE, or no IDLE within park_timeout_s),
//             disabled, or, after a fault, reporting a FAULT state settled
//             (or park_timeout_s passed since the fault): parking/fault may
//             end and the process exit.
// Requests: ENGAGE when the host engages, PARK as soon as the host parks or
// faults (a fault of a base is latched by its driver, which keeps sending
// PARK). RESET (base in FAULT_2 only) and DISABLE are sent only on the
// operator's request (RequestReset, RequestEmergencyDisable: async-signal-safe).
//
// Faults returned by Tick: platform_fault (FAULT_1/2/3 or a non-zero latched
// fault word; and an operator emergency DISABLE), platform_feedback_lost (no
// feedback for feedback_timeout_s while commanding), platform_engage_timeout.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cybercue/host/host_loop.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/transport/platform_feedback.h"

namespace cybercue::drivers {
class MoogDriver;
class MoogLink;
class RigOutput;
}  // namespace cybercue::drivers

namespace cybercue::host {

// At most this many moog6dof2000e:// outputs (each tick record carries their
// feedback to the log).
inline constexpr int kMaxBases = 2;

struct PlatformOutputParams {
  double engage_timeout_s = 20.0;   // s, engage request -> ENGAGED, else platform_engage_timeout
  double park_timeout_s = 30.0;     // s, PARK -> IDLE (or a fault -> settled) before the host gives up waiting
  double feedback_timeout_s = 0.5;  // s without feedback while commanding -> platform_feedback_lost
  void Validate() const;            // InputError naming the flag
};

// One run row's view of a base (run CSV columns base_state, base_fault,
// base_x .. base_yaw).
struct BaseRow {
  int32_t state = -1;                   // machine state (low nibble); -1: no feedback yet
  uint32_t fault = 0;                   // latched fault word
  double pose[6] = {0, 0, 0, 0, 0, 0};  // m, rad (cybercue frame, from neutral)
};

class PlatformOutputs {
 public:
  // Parses and opens every URL (InputError, one line: an unknown scheme, a
  // platform file without the limits a Moog base needs, a port that cannot
  // bind, a template or device that cannot be opened). dt: the host tick.
  PlatformOutputs(const std::vector<std::string>& urls, const platform::PlatformConfig& platform, double dt,
                  const PlatformOutputParams& p);
  ~PlatformOutputs();
  PlatformOutputs(const PlatformOutputs&) = delete;
  PlatformOutputs& operator=(const PlatformOutputs&) = delete;

  void Start();  // the links' and rigs' threads
  // After Start: runs those threads SCHED_FIFO at `priority` (the host: one
  // below its loop, beside the writer), so load cannot pause the base's
  // command stream. Returns one line per refused setting.
  std::vector<std::string> SetThreadsFifo(int priority);
  void Stop();  // joins them (the last command sent is the last one handed over)
  // Keep one BaseRow per kept run row, up to n (the tick never grows it).
  void ReserveRows(size_t n);

  // The tick's side. Each runs in the tick: no allocation, no locks, no blocking.
  bool ready() const noexcept;
  bool done(int64_t now_ns) const noexcept;
  // One tick: `state` is the host's state after this tick's transitions,
  // pose/legs the setpoint published (m, rad, m), row_kept whether this tick
  // produced a kept run row. Returns a new fault (kNone most ticks) and
  // leaves the feedback taken this tick in feedback(0 .. feedback_count()-1).
  FaultCode Tick(int64_t now_ns, int64_t utime, int64_t seq, HostState state, const double* pose, const double* legs,
                 bool row_kept) noexcept;
  int feedback_count() const noexcept { return n_fb_; }
  const transport::PlatformFeedbackMsg& feedback(int i) const noexcept { return fb_[i]; }

  // Operator requests, taken by the next tick. Async-signal-safe.
  void RequestReset() noexcept { request_.store(1, std::memory_order_relaxed); }
  void RequestEmergencyDisable() noexcept { request_.store(2, std::memory_order_relaxed); }

  int bases() const { return static_cast<int>(bases_.size()); }
  // After the run: the CSV columns (base_* for the first base, base2_* for
  // the second), and one report line per output (state, fault, counts).
  io::ExtraColumns Columns() const;
  std::vector<std::string> Report() const;
  // The same as a JSON member for the timing JSON: "platform_outputs": [...]
  // (per Moog base: url, driver_state, driver_fault, base_state, base_fault_word,
  // park_timed_out, commands_sent, feedback, undecodable, clamped, send_errors,
  // resets_sent, resets_refused; per rig: url, frames, write_errors).
  std::string JsonMember() const;

 private:
  struct Base;
  std::vector<std::unique_ptr<Base>> bases_;
  std::vector<std::unique_ptr<drivers::RigOutput>> rigs_;
  std::vector<std::string> rig_urls_;
  PlatformOutputParams p_;
  std::atomic<int> request_{0};
  bool disabled_by_operator_ = false;
  int n_fb_ = 0;
  transport::PlatformFeedbackMsg fb_[kMaxBases];
};

}  // namespace cybercue::host
