#pragma once
// The host's side of a Moog 6DOF2000E-class base: the driver's state machine
// (a block stepped by the 100 Hz tick) and the link (one I/O thread that
// sends the 60 Hz command stream and receives the base's feedback).
//
// State machine (MoogDriver::Step, once per tick, dt = DriverParams::dt):
//
//   idle ─engage─► mode_select ─DOF mode─► engaging ─ENGAGED─► engaged
//                  (DOF_MODE)              (ENGAGE, neutral)   (NEW_POSITION)
//     engaged/engaging/mode_select ─park─► parking (PARK) ─IDLE─► parked
//     any active state ─fault─► fault (PARK, latched) ─reset (FAULT_2 only)─► resetting (RESET) ─IDLE─► idle
//     any state ─emergency disable─► disabled (DISABLE, latched)
//
// Faults (latched until an operator reset): FAULT_1/2/3 or a non-zero
// latched fault word in the feedback (platform_fault); no feedback for
// longer than feedback_timeout_s while commanding (platform_feedback_lost);
// no ENGAGED within engage_timeout_s of the engage request
// (platform_engage_timeout). A park that sees no IDLE within park_timeout_s
// ends in parked with park_timed_out() set. RESET is sent only on a reset
// request while the base reports FAULT_2 (for at most 5 s: then back to
// fault); DISABLE only on an emergency
// request. No NEW_POSITION is sent before ENGAGE.
//
// Every NEW_POSITION pose is inside the envelope, and consecutive tick
// outputs differ by at most velocity_max * dt per axis (the link's 60 Hz
// resampling of this piecewise-linear path keeps each 1/60 s step within
// velocity_max / 60, and the link clamps once more).
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "cybercue/drivers/moog_codec.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/rt/spsc_queue.h"

namespace cybercue::drivers {

enum class DriverState : int32_t {
  kIdle,
  kModeSelect,
  kEngaging,
  kEngaged,
  kParking,
  kParked,
  kFault,
  kResetting,
  kDisabled
};
const char* DriverStateName(DriverState s);

enum class DriverFault : int32_t { kNone = 0, kPlatformFault, kFeedbackLost, kEngageTimeout };
// "platform_fault", "platform_feedback_lost", "platform_engage_timeout".
const char* DriverFaultName(DriverFault f);

enum class Request : int32_t { kNone, kEngage, kPark, kReset, kEmergencyDisable };

struct DriverParams {
  moog::Heave heave = moog::Heave::kE16;
  platform::PoseLimits limits;      // needs the envelope and velocity_max
  double dt = 0.01;                 // s, tick period
  double engage_timeout_s = 20.0;   // s, engage request -> ENGAGED (the real base takes ~11 s)
  double park_timeout_s = 30.0;     // s, PARK -> IDLE before giving up waiting
  double feedback_timeout_s = 0.5;  // s without feedback while commanding -> platform_feedback_lost
  // Throws InputError naming the field (and RequireDriverLimits' message).
  void Validate(const std::string& source) const;
};

// One feedback packet and when it arrived (CLOCK_MONOTONIC, ns).
struct FeedbackRecord {
  int64_t arrival_ns = 0;
  moog::FeedbackPacket packet;
};

// What the tick hands the link: the command word and the pose (cybercue
// frame) at tick time t_ns. word 0: send nothing.
struct CommandRecord {
  int64_t t_ns = 0;
  uint32_t word = 0;
  double pose[6] = {0, 0, 0, 0, 0, 0};
};

class MoogDriver {
 public:
  explicit MoogDriver(const DriverParams& p);  // Validate()s
  void Reset() noexcept;

  // One tick: `request` (kNone most ticks), the host's pose setpoint
  // (used in engaged), the newest feedback since the last step (null: none).
  // Runs in the tick: no allocation, no locks, no blocking.
  CommandRecord Step(int64_t now_ns, Request request, const washout::Pose& setpoint,
                     const FeedbackRecord* feedback) noexcept;

  DriverState state() const { return state_; }
  DriverFault fault() const { return fault_; }
  bool park_timed_out() const { return park_timed_out_; }
  int64_t resets_refused() const { return resets_refused_; }
  bool has_feedback() const { return have_feedback_; }
  const moog::FeedbackPacket& last_feedback() const { return last_fb_; }
  const DriverParams& params() const { return p_; }

 private:
  void Fault(DriverFault f) noexcept;
  moog::State fb_state() const noexcept { return last_fb_.state(); }
  bool Commanding() const noexcept;
  void Limit(const washout::Pose& target) noexcept;

  DriverParams p_;
  DriverState state_ = DriverState::kIdle;
  DriverFault fault_ = DriverFault::kNone;
  bool park_timed_out_ = false;
  int64_t resets_refused_ = 0;
  int64_t phase_start_ns_ = 0;
  int64_t engage_start_ns_ = 0;
  int64_t last_fb_ns_ = 0;
  int64_t commanding_since_ns_ = 0;
  bool have_feedback_ = false;
  moog::FeedbackPacket last_fb_;
  washout::Pose out_ = washout::Pose::Zero();  // last commanded pose (cybercue frame)
};

// The socket side: one I/O thread sends CommandRecords resampled to
// `send_hz` (linear between the two newest tick records, one tick behind;
// clamped into the envelope and to velocity_max / send_hz per step) to
// ADDR:PORT and pushes every feedback packet it receives.
struct LinkParams {
  std::string addr = "127.0.0.1";
  uint16_t port = moog::kBasePort;
  uint16_t bind_port = 0;  // local port (0: any)
  double send_hz = 60.0;
  double tick_dt = 0.01;  // s, the resampling delay (one tick)
  moog::Heave heave = moog::Heave::kE16;
  platform::PoseLimits limits;
};

struct LinkCounts {
  int64_t sent = 0, received = 0, undecodable = 0, send_errors = 0, clamped = 0;
};

class MoogLink {
 public:
  // Opens and binds the socket: InputError "<what>: cannot bind UDP port N: <reason>".
  explicit MoogLink(const LinkParams& p);
  ~MoogLink();
  MoogLink(const MoogLink&) = delete;
  MoogLink& operator=(const MoogLink&) = delete;
  void Start();
  void Stop();

  // Tick side. Runs in the tick: no allocation, no locks, no blocking.
  bool Push(const CommandRecord& c) noexcept { return commands_.Push(c); }
  // The newest feedback received since the last call (false: none).
  // Runs in the tick: no allocation, no locks, no blocking.
  bool PopNewest(FeedbackRecord& out) noexcept;

  LinkCounts counts() const;
  uint16_t local_port() const { return local_port_; }
  // The I/O thread (after Start), for its scheduling.
  unsigned long native_handle() { return thread_.native_handle(); }

 private:
  void Run();
  LinkParams p_;
  int fd_ = -1;
  uint16_t local_port_ = 0;
  rt::SpscQueue<CommandRecord> commands_{64};
  rt::SpscQueue<FeedbackRecord> feedback_{256};
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::atomic<int64_t> sent_{0}, received_{0}, undecodable_{0}, send_errors_{0}, clamped_{0};
};

// The pose clamp shared by driver, link and emulator: each axis into
// [lo, hi]. Returns true when something was clamped.
bool ClampToEnvelope(const platform::PoseLimits& l, double* pose) noexcept;

int64_t MonotonicNs() noexcept;

}  // namespace cybercue::drivers
