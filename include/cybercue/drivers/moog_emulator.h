#pragma once
// An emulated Moog 6DOF2000E-class base: the base's side of the protocol
// (moog_codec.h) for rehearsals and tests. EmulatedBase is the model (pure,
// time passed in); RunMoogEmulator serves it on a UDP port, replies one
// feedback packet to the sender of every command, and logs every command.
//
// Model (times in s, poses in cybercue's frame, m and rad):
//   POWER_UP -> IDLE at once. DOF_MODE in IDLE selects DOF mode (0x20).
//   ENGAGE in IDLE with DOF mode: STANDBY for engage_time_s, the pose
//   moving from settled to the ENGAGE pose, then ENGAGED. ENGAGE without DOF
//   mode is ignored.
//   ENGAGED: NEW_POSITION sets the target; the pose follows it at no more
//   than velocity_max (a rate-limited response).
//   PARK in STANDBY/ENGAGED: PARKING, the pose moving to settled at
//   velocity_max, then IDLE.
//   Faults (latched, the pose then moves to settled): a NEW_POSITION outside
//   the envelope (FAULT_2, CMD_RANGE_ERR 0x0200); a NEW_POSITION step larger
//   than velocity_max * max(elapsed, 1/60 s) * (1 + step_tolerance)
//   (FAULT_2, ENVELOPE 0x0002); no command for command_timeout_s from ENGAGE
//   on (FAULT_2, COMM 0x0008); fault_at_s after ENGAGED (FAULT_2, ESTOP
//   0x8000). RESET in FAULT_2 returns to IDLE with the fault word cleared;
//   DISABLE gives DISABLED (latched).
//   silence_at_s after ENGAGED the feedback stops (the base goes on).
// The real base's command timeout is not public: command_timeout_s is the
// emulator's assumption.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include "cybercue/drivers/moog_codec.h"
#include "cybercue/platform/platform_config.h"

namespace cybercue::drivers {

struct EmulatorParams {
  uint16_t port = moog::kBasePort;
  moog::Heave heave = moog::Heave::kE16;
  platform::PoseLimits limits;     // envelope and velocity_max
  double engage_time_s = 2.0;      // s, STANDBY -> ENGAGED (the real base: about 11 s)
  double command_timeout_s = 0.2;  // s, assumed
  double fault_at_s = -1.0;        // s after ENGAGED; < 0: never
  double silence_at_s = -1.0;      // s after ENGAGED; < 0: never
  double step_tolerance = 0.05;    // -, relative slack of the velocity-step check
  double duration_s = -1.0;        // s, exit after this long; < 0: until stopped
  std::string log_file;            // CSV of every command; empty: none
  void Validate() const;
};

class EmulatedBase {
 public:
  explicit EmulatedBase(const EmulatorParams& p);
  void Command(const moog::CommandPacket& c, double t) noexcept;
  void Advance(double t) noexcept;
  moog::FeedbackPacket Feedback() const noexcept;
  moog::State state() const { return state_; }
  uint32_t fault_word() const { return fault_; }
  bool silenced(double t) const noexcept;
  const washout::Pose& pose() const { return pose_; }

 private:
  void Fault(uint32_t bits) noexcept;
  void MoveToward(const washout::Pose& target, double dt) noexcept;

  EmulatorParams p_;
  moog::State state_ = moog::State::kIdle;
  uint32_t mode_ = 0;
  uint32_t fault_ = 0;
  washout::Pose pose_, target_, settled_, last_cmd_;
  bool have_last_cmd_ = false;
  double t_ = 0, last_cmd_t_ = 0, standby_t_ = 0, engaged_t_ = -1;
  bool fault_at_fired_ = false;
  bool streaming_ = false;  // from ENGAGE on, commands must keep coming
};

// Serves an EmulatedBase on UDP `port` (all interfaces) until *stop is set
// or duration_s passed. Throws InputError for a port that cannot bind and a
// log file that cannot be written. Returns 0.
int RunMoogEmulator(const EmulatorParams& p, const std::atomic<int>* stop);

}  // namespace cybercue::drivers
