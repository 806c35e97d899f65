#include "cybercue/drivers/moog_driver.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include "cybercue/error.h"

namespace cybercue::drivers {

namespace {
constexpr double kResetWaitS = 5.0;  // s a RESET may take before the driver gives up on it
}  // namespace

int64_t MonotonicNs() noexcept {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

bool ClampToEnvelope(const platform::PoseLimits& l, double* q) noexcept {
  bool clamped = false;
  for (int i = 0; i < 6; ++i) {
    const double c = std::clamp(q[i], l.lo[i], l.hi[i]);
    if (c != q[i] || !std::isfinite(q[i])) clamped = true;
    q[i] = std::isfinite(q[i]) ? c : 0.0;
  }
  return clamped;
}

const char* DriverStateName(DriverState s) {
  switch (s) {
    case DriverState::kIdle:
      return "idle";
    case DriverState::kModeSelect:
      return "mode_select";
    case DriverState::kEngaging:
      return "engaging";
    case DriverState::kEngaged:
      return "engaged";
    case DriverState::kParking:
      return "parking";
    case DriverState::kParked:
      return "parked";
    case DriverState::kFault:
      return "fault";
    case DriverState::kResetting:
      return "resetting";
    case DriverState::kDisabled:
      return "disabled";
  }
  return "?";
}

const char* DriverFaultName(DriverFault f) {
  switch (f) {
    case DriverFault::kNone:
      return "none";
    case DriverFault::kPlatformFault:
      return "platform_fault";
    case DriverFault::kFeedbackLost:
      return "platform_feedback_lost";
    case DriverFault::kEngageTimeout:
      return "platform_engage_timeout";
  }
  return "?";
}

void DriverParams::Validate(const std::string& source) const {
  platform::PlatformConfig c;
  c.geometry.source = source;
  c.limits = limits;
  platform::RequireDriverLimits(c, "moog6dof2000e://");
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(source + ": " + name + " must be > 0 s (got " + std::to_string(v) + ")");
  };
  positive(dt, "dt");
  positive(engage_timeout_s, "engage_timeout_s");
  positive(park_timeout_s, "park_timeout_s");
  positive(feedback_timeout_s, "feedback_timeout_s");
}

MoogDriver::MoogDriver(const DriverParams& p) : p_(p) {
  p_.Validate("moog6dof2000e driver");
  Reset();
}

void MoogDriver::Reset() noexcept {
  state_ = DriverState::kIdle;
  fault_ = DriverFault::kNone;
  park_timed_out_ = false;
  resets_refused_ = 0;
  phase_start_ns_ = engage_start_ns_ = last_fb_ns_ = commanding_since_ns_ = 0;
  have_feedback_ = false;
  last_fb_ = {};
  out_.setZero();
}

void MoogDriver::Fault(DriverFault f) noexcept {
  if (state_ == DriverState::kFault || state_ == DriverState::kDisabled) return;
  fault_ = f;
  state_ = DriverState::kFault;
}

bool MoogDriver::Commanding() const noexcept {
  return state_ == DriverState::kModeSelect || state_ == DriverState::kEngaging || state_ == DriverState::kEngaged ||
         state_ == DriverState::kParking;
}

// Moves out_ toward target: inside the envelope, each axis by at most
// velocity_max * dt.
void MoogDriver::Limit(const washout::Pose& target) noexcept {
  double q[6];
  for (int i = 0; i < 6; ++i) q[i] = target[i];
  ClampToEnvelope(p_.limits, q);
  for (int i = 0; i < 6; ++i) {
    const double step = p_.limits.vmax[i] * p_.dt;
    out_[i] = std::clamp(q[i], out_[i] - step, out_[i] + step);
  }
}

CommandRecord MoogDriver::Step(int64_t now_ns, Request request, const washout::Pose& setpoint,
                               const FeedbackRecord* fb) noexcept {
  using moog::State;
  if (fb) {
    have_feedback_ = true;
    last_fb_ = fb->packet;
    last_fb_ns_ = fb->arrival_ns;
  }

  // Requests. An emergency disable wins over everything and latches.
  if (request == Request::kEmergencyDisable) state_ = DriverState::kDisabled;
  const auto start_phase = [&](DriverState s) {
    state_ = s;
    phase_start_ns_ = now_ns;
  };
  if (request == Request::kEngage && (state_ == DriverState::kIdle || state_ == DriverState::kParked)) {
    start_phase(DriverState::kModeSelect);
    engage_start_ns_ = commanding_since_ns_ = now_ns;
    park_timed_out_ = false;
    out_.setZero();
  } else if (request == Request::kPark && (state_ == DriverState::kModeSelect || state_ == DriverState::kEngaging ||
                                           state_ == DriverState::kEngaged)) {
    start_phase(DriverState::kParking);
  } else if (request == Request::kReset) {
    if (state_ == DriverState::kFault && have_feedback_ && fb_state() == State::kFault2)
      start_phase(DriverState::kResetting);
    else
      ++resets_refused_;
  }

  // Faults reported by the base or by its silence (while commanding).
  if (state_ != DriverState::kFault && state_ != DriverState::kDisabled && state_ != DriverState::kResetting &&
      state_ != DriverState::kIdle) {
    if (have_feedback_ && last_fb_ns_ >= commanding_since_ns_ && (moog::IsFault(fb_state()) || last_fb_.fault != 0))
      Fault(DriverFault::kPlatformFault);
    else if (Commanding()) {
      const int64_t since = std::max(commanding_since_ns_, have_feedback_ ? last_fb_ns_ : int64_t{0});
      if (static_cast<double>(now_ns - since) * 1e-9 > p_.feedback_timeout_s) Fault(DriverFault::kFeedbackLost);
    }
  }

  // Transitions on the base's state.
  const double s_in_phase = static_cast<double>(now_ns - phase_start_ns_) * 1e-9;
  const bool fresh = have_feedback_ && last_fb_ns_ >= phase_start_ns_;
  switch (state_) {
    case DriverState::kModeSelect:
      if (fresh && last_fb_.mode() == moog::kModeDof && fb_state() == State::kIdle) start_phase(DriverState::kEngaging);
      break;
    case DriverState::kEngaging:
      if (fresh && fb_state() == State::kEngaged) start_phase(DriverState::kEngaged);
      break;
    case DriverState::kParking:
      if (fresh && fb_state() == State::kIdle) {
        start_phase(DriverState::kParked);
      } else if (s_in_phase > p_.park_timeout_s) {
        park_timed_out_ = true;
        start_phase(DriverState::kParked);
      }
      break;
    case DriverState::kResetting:
      if (fresh && fb_state() == State::kIdle && last_fb_.fault == 0) {
        state_ = DriverState::kIdle;
        fault_ = DriverFault::kNone;
      } else if (s_in_phase > kResetWaitS) {
        state_ = DriverState::kFault;  // the reset did not take: back to PARK, still latched
      }
      break;
    default:
      break;
  }
  if ((state_ == DriverState::kModeSelect || state_ == DriverState::kEngaging) &&
      static_cast<double>(now_ns - engage_start_ns_) * 1e-9 > p_.engage_timeout_s)
    Fault(DriverFault::kEngageTimeout);

  CommandRecord c;
  c.t_ns = now_ns;
  switch (state_) {
    case DriverState::kIdle:
      c.word = 0;
      break;
    case DriverState::kModeSelect:
      c.word = static_cast<uint32_t>(moog::Command::kDofMode);
      break;
    case DriverState::kEngaging:
      c.word = static_cast<uint32_t>(moog::Command::kEngage);
      break;
    case DriverState::kEngaged:
      Limit(setpoint);
      c.word = static_cast<uint32_t>(moog::Command::kNewPosition);
      break;
    case DriverState::kParking:
    case DriverState::kParked:
    case DriverState::kFault:
      c.word = static_cast<uint32_t>(moog::Command::kPark);
      break;
    case DriverState::kResetting:
      c.word = static_cast<uint32_t>(moog::Command::kReset);
      break;
    case DriverState::kDisabled:
      c.word = static_cast<uint32_t>(moog::Command::kDisable);
      break;
  }
  for (int i = 0; i < 6; ++i) c.pose[i] = out_[i];
  return c;
}

// ---------------------------------------------------------------- link

MoogLink::MoogLink(const LinkParams& p) : p_(p) {
  const std::string what = "moog6dof2000e://" + p.addr + ":" + std::to_string(p.port);
  if (!(p.send_hz > 0.0 && p.send_hz <= 1000.0)) throw InputError(what + ": send rate must be in (0, 1000] Hz");
  in_addr a{};
  if (inet_pton(AF_INET, p.addr.c_str(), &a) != 1) throw InputError(what + ": '" + p.addr + "' is not an IPv4 address");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError(what + ": cannot open a UDP socket: " + std::strerror(errno));
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(p.bind_port);
  local.sin_addr.s_addr = htonl(INADDR_ANY);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    throw InputError(what + ": cannot bind UDP port " + std::to_string(p.bind_port) + ": " + std::strerror(e));
  }
  socklen_t len = sizeof local;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&local), &len);
  local_port_ = ntohs(local.sin_port);
}

MoogLink::~MoogLink() {
  Stop();
  if (fd_ >= 0) ::close(fd_);
}

void MoogLink::Start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this] { Run(); });
}

void MoogLink::Stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

bool MoogLink::PopNewest(FeedbackRecord& out) noexcept {
  bool any = false;
  FeedbackRecord r;
  while (feedback_.Pop(r)) {
    out = r;
    any = true;
  }
  return any;
}

LinkCounts MoogLink::counts() const {
  return {sent_.load(), received_.load(), undecodable_.load(), send_errors_.load(), clamped_.load()};
}

void MoogLink::Run() {
  sockaddr_in dst{};
  dst.sin_family = AF_INET;
  dst.sin_port = htons(p_.port);
  inet_pton(AF_INET, p_.addr.c_str(), &dst.sin_addr);
  const int64_t period = static_cast<int64_t>(std::llround(1e9 / p_.send_hz));
  const int64_t delay = static_cast<int64_t>(std::llround(p_.tick_dt * 1e9));
  CommandRecord prev, cur;
  bool have_prev = false, have_cur = false;
  double sent_pose[6] = {0, 0, 0, 0, 0, 0};
  uint32_t sent_word = 0;
  int64_t next = MonotonicNs();
  while (!stop_.load(std::memory_order_relaxed)) {
    // Receive until the next send deadline.
    for (;;) {
      const int64_t now = MonotonicNs();
      if (now >= next) break;
      pollfd pfd{fd_, POLLIN, 0};
      const int ms = static_cast<int>((next - now + 999999) / 1000000);
      if (::poll(&pfd, 1, ms) <= 0) continue;
      uint8_t buf[256];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) continue;
      FeedbackRecord r;
      r.arrival_ns = MonotonicNs();
      if (moog::DecodeFeedback(buf, static_cast<size_t>(n), r.packet)) {
        received_.fetch_add(1, std::memory_order_relaxed);
        feedback_.Push(r);
      } else {
        undecodable_.fetch_add(1, std::memory_order_relaxed);
      }
    }
    next += period;
    const int64_t now = MonotonicNs();
    if (now > next + 10 * period) next = now + period;  // after a stall, do not burst

    CommandRecord c;
    while (commands_.Pop(c)) {
      prev = cur;
      have_prev = have_cur;
      cur = c;
      have_cur = true;
    }
    if (!have_cur || cur.word == 0) continue;
    // The pose one tick behind now, linear between the two newest records.
    const int64_t ts = now - delay;
    double q[6];
    for (int i = 0; i < 6; ++i) q[i] = cur.pose[i];
    if (have_prev && prev.word == cur.word && cur.t_ns > prev.t_ns && ts < cur.t_ns) {
      const double a =
          std::clamp(static_cast<double>(ts - prev.t_ns) / static_cast<double>(cur.t_ns - prev.t_ns), 0.0, 1.0);
      for (int i = 0; i < 6; ++i) q[i] = prev.pose[i] + a * (cur.pose[i] - prev.pose[i]);
    }
    bool clamped = ClampToEnvelope(p_.limits, q);
    const auto newpos = static_cast<uint32_t>(moog::Command::kNewPosition);
    if (cur.word == newpos && sent_word == newpos) {
      for (int i = 0; i < 6; ++i) {
        const double step = p_.limits.vmax[i] / p_.send_hz;
        const double lim = std::clamp(q[i], sent_pose[i] - step, sent_pose[i] + step);
        if (lim != q[i]) clamped = true;
        q[i] = lim;
      }
    } else if (cur.word == newpos) {
      // The first NEW_POSITION follows ENGAGE at neutral: limit from there.
      for (int i = 0; i < 6; ++i) {
        const double step = p_.limits.vmax[i] / p_.send_hz;
        const double lim = std::clamp(q[i], -step, step);
        if (lim != q[i]) clamped = true;
        q[i] = lim;
      }
    }
    if (clamped) clamped_.fetch_add(1, std::memory_order_relaxed);
    moog::CommandPacket pkt;
    pkt.word = cur.word;
    washout::Pose pose;
    // ENGAGE carries the base's neutral pose (zeros in cybercue's frame).
    if (cur.word == static_cast<uint32_t>(moog::Command::kEngage))
      pose.setZero();
    else
      for (int i = 0; i < 6; ++i) pose[i] = q[i];
    pkt.dof = moog::DofFromPose(pose, p_.heave);
    uint8_t bytes[moog::kCommandBytes];
    moog::EncodeCommand(pkt, bytes);
    if (::sendto(fd_, bytes, sizeof bytes, 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst) ==
        static_cast<ssize_t>(sizeof bytes))
      sent_.fetch_add(1, std::memory_order_relaxed);
    else
      send_errors_.fetch_add(1, std::memory_order_relaxed);
    for (int i = 0; i < 6; ++i) sent_pose[i] = pose[i];
    sent_word = cur.word;
  }
}

}  // namespace cybercue::drivers
