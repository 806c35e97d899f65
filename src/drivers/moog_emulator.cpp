#include "cybercue/drivers/moog_emulator.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>

#include "cybercue/drivers/moog_driver.h"
#include "cybercue/error.h"

namespace cybercue::drivers {

using moog::State;

void EmulatorParams::Validate() const {
  platform::PlatformConfig c;
  c.geometry.source = "platform-emulator";
  c.limits = limits;
  platform::RequireDriverLimits(c, "platform-emulator");
  if (!(engage_time_s >= 0.0)) throw InputError("platform-emulator: --engage-time must be >= 0 s");
  if (!(command_timeout_s > 0.0)) throw InputError("platform-emulator: --command-timeout must be > 0 s");
  if (!(step_tolerance >= 0.0)) throw InputError("platform-emulator: step tolerance must be >= 0");
}

EmulatedBase::EmulatedBase(const EmulatorParams& p) : p_(p) {
  settled_.setZero();
  settled_[washout::kZ] = -moog::kE11NeutralHeave;  // settled is 0.2286 m below neutral (z down)
  pose_ = target_ = settled_;
  last_cmd_.setZero();
}

void EmulatedBase::Fault(uint32_t bits) noexcept {
  fault_ |= bits;
  if (!moog::IsFault(state_)) state_ = State::kFault2;
  target_ = settled_;
  streaming_ = false;
}

bool EmulatedBase::silenced(double t) const noexcept {
  return p_.silence_at_s >= 0.0 && engaged_t_ >= 0.0 && t - engaged_t_ >= p_.silence_at_s;
}

void EmulatedBase::Command(const moog::CommandPacket& c, double t) noexcept {
  Advance(t);
  const double elapsed = t - last_cmd_t_;
  last_cmd_t_ = t;
  const washout::Pose q = moog::PoseFromDof(c.dof, p_.heave);
  switch (static_cast<moog::Command>(c.word)) {
    case moog::Command::kDisable:
      state_ = State::kDisabled;
      streaming_ = false;
      return;
    case moog::Command::kReset:
      if (state_ == State::kFault2) {
        state_ = State::kIdle;
        fault_ = 0;
        mode_ = 0;
        have_last_cmd_ = false;
      }
      return;
    default:
      break;
  }
  if (moog::IsFault(state_) || state_ == State::kDisabled) return;
  switch (static_cast<moog::Command>(c.word)) {
    case moog::Command::kDofMode:
      if (state_ == State::kIdle) mode_ = moog::kModeDof;
      break;
    case moog::Command::kEngage:
      if (state_ == State::kIdle && mode_ == moog::kModeDof) {
        state_ = State::kStandby;
        standby_t_ = t;
        target_ = q;
        streaming_ = true;
        last_cmd_ = q;
        have_last_cmd_ = true;
      }
      break;
    case moog::Command::kPark:
      if (state_ == State::kStandby || state_ == State::kEngaged) {
        state_ = State::kParking;
        target_ = settled_;
      }
      break;
    case moog::Command::kNewPosition: {
      if (state_ != State::kEngaged) break;
      for (int i = 0; i < 6; ++i) {
        const double tol = 1e-6;  // f32 on the wire
        if (!std::isfinite(q[i]) || q[i] < p_.limits.lo[i] - tol || q[i] > p_.limits.hi[i] + tol) {
          Fault(moog::kFaultCmdRange);
          return;
        }
      }
      if (have_last_cmd_) {
        const double span = std::max(elapsed, 1.0 / 60.0) * (1.0 + p_.step_tolerance);
        for (int i = 0; i < 6; ++i)
          if (std::abs(q[i] - last_cmd_[i]) > p_.limits.vmax[i] * span + 1e-6) {
            Fault(moog::kFaultEnvelope);
            return;
          }
      }
      last_cmd_ = q;
      have_last_cmd_ = true;
      target_ = q;
      break;
    }
    default:
      break;  // START, INHIBIT: not modelled
  }
}

void EmulatedBase::MoveToward(const washout::Pose& target, double dt) noexcept {
  for (int i = 0; i < 6; ++i) {
    const double step = p_.limits.vmax[i] * dt;
    pose_[i] = std::clamp(target[i], pose_[i] - step, pose_[i] + step);
  }
}

void EmulatedBase::Advance(double t) noexcept {
  const double dt = std::max(0.0, t - t_);
  t_ = t;
  if (streaming_ && t - last_cmd_t_ > p_.command_timeout_s) Fault(moog::kFaultComm);
  if (p_.fault_at_s >= 0.0 && engaged_t_ >= 0.0 && t - engaged_t_ >= p_.fault_at_s && !fault_at_fired_) {
    fault_at_fired_ = true;  // once: a RESET clears it for good
    Fault(moog::kFaultEstop);
  }
  switch (state_) {
    case State::kStandby: {
      // Settled -> ENGAGE pose, linear over engage_time_s.
      const double a = p_.engage_time_s > 0.0 ? std::min(1.0, (t - standby_t_) / p_.engage_time_s) : 1.0;
      pose_ = settled_ + a * (target_ - settled_);
      if (a >= 1.0) {
        state_ = State::kEngaged;
        engaged_t_ = t;
      }
      break;
    }
    case State::kEngaged:
      MoveToward(target_, dt);
      break;
    case State::kParking:
      MoveToward(settled_, dt);
      if ((pose_ - settled_).cwiseAbs().maxCoeff() < 1e-9) {
        state_ = State::kIdle;
        streaming_ = false;
        mode_ = 0;
        have_last_cmd_ = false;
      }
      break;
    case State::kFault1:
    case State::kFault2:
    case State::kFault3:
      MoveToward(settled_, dt);
      break;
    default:
      break;
  }
}

moog::FeedbackPacket EmulatedBase::Feedback() const noexcept {
  moog::FeedbackPacket f;
  f.fault = fault_;
  f.state_word = static_cast<uint32_t>(state_) | mode_;
  f.dof = moog::DofFromPose(pose_, p_.heave);
  return f;
}

int RunMoogEmulator(const EmulatorParams& p, const std::atomic<int>* stop) {
  p.Validate();
  const std::string what = "platform-emulator";
  std::unique_ptr<FILE, int (*)(FILE*)> log(nullptr, &std::fclose);
  if (!p.log_file.empty()) {
    log.reset(std::fopen(p.log_file.c_str(), "w"));
    if (!log) throw InputError(what + ": --log " + p.log_file + ": cannot write: " + std::strerror(errno));
    std::fprintf(log.get(), "t_s,word,command,roll,pitch,heave,surge,yaw,lateral,state,fault\n");
  }
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw InputError(what + ": cannot open a UDP socket: " + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(p.port);
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    const int e = errno;
    ::close(fd);
    if (log) std::remove(p.log_file.c_str());
    throw InputError(what + ": --port " + std::to_string(p.port) + ": cannot bind UDP port: " + std::strerror(e));
  }
  EmulatedBase base(p);
  const int64_t t0 = MonotonicNs();
  const auto now_s = [&] { return static_cast<double>(MonotonicNs() - t0) * 1e-9; };
  while (!(stop && stop->load() != 0)) {
    const double t = now_s();
    if (p.duration_s >= 0.0 && t >= p.duration_s) break;
    base.Advance(t);
    pollfd pfd{fd, POLLIN, 0};
    if (::poll(&pfd, 1, 2) <= 0) continue;
    uint8_t buf[256];
    sockaddr_in from{};
    socklen_t flen = sizeof from;
    const ssize_t n = ::recvfrom(fd, buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &flen);
    if (n < 0) continue;
    moog::CommandPacket c;
    const double tc = now_s();
    if (!moog::DecodeCommand(buf, static_cast<size_t>(n), c)) {
      if (log) std::fprintf(log.get(), "%.6f,,undecodable (%zd bytes),,,,,,,,\n", tc, n);
      continue;
    }
    base.Command(c, tc);
    if (log)
      std::fprintf(log.get(), "%.6f,%u,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%s,0x%04x\n", tc, c.word,
                   moog::CommandName(c.word), c.dof.roll, c.dof.pitch, c.dof.heave, c.dof.surge, c.dof.yaw,
                   c.dof.lateral, moog::StateName(static_cast<uint32_t>(base.state())), base.fault_word());
    if (base.silenced(tc)) continue;
    uint8_t out[moog::kFeedbackBytes];
    moog::EncodeFeedback(base.Feedback(), out);
    ::sendto(fd, out, sizeof out, 0, reinterpret_cast<sockaddr*>(&from), flen);
  }
  ::close(fd);
  return 0;
}

}  // namespace cybercue::drivers
