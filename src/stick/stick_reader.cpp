#include "cybercue/stick/stick_reader.h"

#include <cstdio>
#include <random>

#include "cybercue/error.h"
#include "cybercue/rt/rt_loop.h"

namespace cybercue::stick {
namespace {

int64_t RandomNonzero() {
  std::random_device rd;
  for (;;) {
    const uint64_t v = (static_cast<uint64_t>(rd()) << 32) ^ static_cast<uint64_t>(rd());
    if (v != 0) return static_cast<int64_t>(v);
  }
}

}  // namespace

int64_t ProcessPublisherId() {
  static const int64_t id = RandomNonzero();
  return id;
}

std::string StickStatus::Text() const {
  char buf[256];
  switch (state) {
    case StickState::kConnected:
      std::snprintf(buf, sizeof buf, "stick '%s': connected (u %+.2f deg)", device_name.c_str(), u_deg);
      return buf;
    case StickState::kUnplugged:
      std::snprintf(buf, sizeof buf, "stick '%s': UNPLUGGED -- plug it back in (sending invalid samples)",
                    device_name.c_str());
      return buf;
    case StickState::kStopped:
      break;
  }
  return "stick: stopped";
}

StickReader::StickReader(StickProfile profile, Publish publish, StickReaderOptions options)
    : profile_(std::move(profile)), publish_(std::move(publish)), opt_(options) {
  if (!(opt_.poll_period_ns > 0 && opt_.poll_period_ns <= 2'000'000))
    throw InputError("stick: poll period " + std::to_string(opt_.poll_period_ns) +
                     " ns: must be in (0, 2 ms] (at least 500 Hz)");
  if (!(opt_.heartbeat_ns > 0 && opt_.heartbeat_ns <= 10'000'000))
    throw InputError("stick: heartbeat " + std::to_string(opt_.heartbeat_ns) + " ns: must be in (0, 10 ms]");
  if (!publish_) throw InputError("stick: no publish callback");
  ValidateStickProfile(profile_, profile_.file.empty() ? "stick profile" : profile_.file);
  device_is_guid_ = IsGuid(profile_.device);
  publisher_id_ = ProcessPublisherId();
}

StickReader::~StickReader() { Stop(); }

SDL_Joystick* StickReader::OpenMatching(int index) {
  SDL_Joystick* j = SDL_JoystickOpen(index);
  if (!j) return nullptr;
  if (profile_.axis >= SDL_JoystickNumAxes(j)) {
    SDL_JoystickClose(j);
    return nullptr;
  }
  return j;
}

void StickReader::SetStatusDevice(StickState s, SDL_Joystick* j) {
  if (j) {
    const char* name = SDL_JoystickName(j);
    std::string n = name ? name : "?";
    std::string g = GuidString(j);
    std::lock_guard<std::mutex> lock(mu_);
    name_ = std::move(n);
    guid_ = std::move(g);
  }
  state_.store(static_cast<int32_t>(s), std::memory_order_release);
}

std::vector<std::string> StickReader::Start() {
  Stop();
  const std::string label = profile_.file.empty() ? "stick profile" : profile_.file;
  SDL_JoystickUpdate();  // the device list as of now
  SDL_LockJoysticks();
  const int index = FindJoystick(profile_.device.c_str(), device_is_guid_);
  SDL_Joystick* j = index >= 0 ? SDL_JoystickOpen(index) : nullptr;
  SDL_UnlockJoysticks();
  if (index < 0) {
    const std::string what =
        profile_.device.empty() ? "no joystick found" : "no joystick matches '" + profile_.device + "'";
    throw InputError(label + ": key 'device': " + what + "; " + DescribeJoysticks());
  }
  if (!j)
    throw InputError(label + ": key 'device': SDL cannot open '" +
                     std::string(SDL_JoystickNameForIndex(index) ? SDL_JoystickNameForIndex(index) : "?") +
                     "': " + SDL_GetError());
  const int naxes = SDL_JoystickNumAxes(j);
  if (profile_.axis >= naxes) {
    const std::string name = SDL_JoystickName(j) ? SDL_JoystickName(j) : "?";
    SDL_JoystickClose(j);
    throw InputError(
        label + ": key 'axis': " + std::to_string(profile_.axis) + ", but '" + name + "' has " +
        (naxes > 0 ? std::to_string(naxes) + " axes (0.." + std::to_string(naxes - 1) + ")" : std::string("no axes")));
  }
  nonce_.store(RandomNonzero(), std::memory_order_relaxed);
  polls_ = skipped_ = published_ = invalid_ = events_ = unplugs_ = replugs_ = 0;
  first_deadline_ = last_deadline_ = 0;
  event_to_publish_.Clear();
  SetStatusDevice(StickState::kConnected, j);
  stop_.store(false, std::memory_order_relaxed);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this, j] { Run(j); });
  std::vector<std::string> warnings;
  if (opt_.fifo_priority > 0) {
    const std::string w = rt::SetThreadFifo(static_cast<unsigned long>(thread_.native_handle()), opt_.fifo_priority);
    if (!w.empty()) warnings.push_back("stick reader: " + w);
  }
  return warnings;
}

void StickReader::Stop() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
  state_.store(static_cast<int32_t>(StickState::kStopped), std::memory_order_release);
}

void StickReader::Run(SDL_Joystick* j) {
  const int64_t period = opt_.poll_period_ns;
  const int64_t nonce = nonce_.load(std::memory_order_relaxed);
  const char* device = profile_.device.c_str();
  int64_t seq = 0;
  int last_raw = 0;
  bool have_raw = false;  // forces an event on the first poll of a device
  int64_t last_publish_ns = 0;
  int64_t next_open_try_ns = 0;
  int64_t pending_skip = 0;
  int64_t next = rt::MonotonicNs();
  transport::StickMsg m;
  m.publisher_id = publisher_id_;
  m.session_nonce = nonce;

  while (!stop_.load(std::memory_order_relaxed)) {
    rt::RtLoop::SleepUntil(next);
    const int64_t t_poll = rt::MonotonicNs();
    SDL_JoystickUpdate();
    if (polls_.load(std::memory_order_relaxed) == 0) first_deadline_.store(next, std::memory_order_relaxed);
    // The deadline before the count: a reader that sees the count sees this deadline or a later one.
    last_deadline_.store(next, std::memory_order_relaxed);
    if (pending_skip) skipped_.fetch_add(pending_skip, std::memory_order_relaxed);
    pending_skip = 0;
    polls_.fetch_add(1, std::memory_order_release);
    bool event = false;

    if (j && !SDL_JoystickGetAttached(j)) {  // unplugged
      SDL_JoystickClose(j);
      j = nullptr;
      have_raw = false;
      event = true;
      unplugs_.fetch_add(1, std::memory_order_relaxed);
      SetStatusDevice(StickState::kUnplugged, nullptr);
    }
    if (!j && t_poll >= next_open_try_ns) {  // scan for the device to come back
      SDL_LockJoysticks();
      const int index = FindJoystick(device, device_is_guid_);
      if (index >= 0) {
        j = OpenMatching(index);
        // A matching name without the profile's axis: do not reopen it at 2 kHz.
        if (!j) next_open_try_ns = t_poll + 500'000'000;
      }
      SDL_UnlockJoysticks();
      if (j) {
        event = true;
        replugs_.fetch_add(1, std::memory_order_relaxed);
        SetStatusDevice(StickState::kConnected, j);
      }
    }

    int raw = 0;
    if (j) {
      raw = SDL_JoystickGetAxis(j, profile_.axis);
      if (!have_raw || raw != last_raw) event = true;
      have_raw = true;
      last_raw = raw;
    }

    if (event || t_poll - last_publish_ns >= opt_.heartbeat_ns) {
      m.utime = rt::RealtimeUs();
      m.seq = seq++;
      if (j) {
        m.u = MapAxis(profile_, raw);
        m.flags = 0;
      } else {
        m.u = 0.0;
        m.flags = transport::stick_flags::kInvalid;
        invalid_.fetch_add(1, std::memory_order_relaxed);
      }
      publish_(m);
      const int64_t done = rt::MonotonicNs();
      if (event) {
        event_to_publish_.Record(done - t_poll);
        events_.fetch_add(1, std::memory_order_relaxed);
      }
      last_publish_ns = t_poll;
      raw_.store(raw, std::memory_order_relaxed);
      u_deg_.store(m.u, std::memory_order_relaxed);
      published_.store(seq, std::memory_order_relaxed);
    }

    next += period;
    const int64_t now = rt::MonotonicNs();
    if (now > next) {  // overran: skip to the first deadline still ahead, never burst
      const int64_t skipped = (now - next) / period + 1;
      next += skipped * period;
      pending_skip = skipped;  // counted with the next poll, so the grid identity holds
    }
  }
  if (j) SDL_JoystickClose(j);
}

StickStatus StickReader::status() const {
  StickStatus s;
  s.state = static_cast<StickState>(state_.load(std::memory_order_acquire));
  {
    std::lock_guard<std::mutex> lock(mu_);
    s.device_name = name_;
    s.guid = guid_;
  }
  s.polls = polls_.load(std::memory_order_acquire);
  s.skipped_deadlines = skipped_.load(std::memory_order_relaxed);
  s.first_deadline_ns = first_deadline_.load(std::memory_order_relaxed);
  s.last_deadline_ns = last_deadline_.load(std::memory_order_relaxed);
  s.published = published_.load(std::memory_order_relaxed);
  s.invalid_published = invalid_.load(std::memory_order_relaxed);
  s.events = events_.load(std::memory_order_relaxed);
  s.unplugs = unplugs_.load(std::memory_order_relaxed);
  s.replugs = replugs_.load(std::memory_order_relaxed);
  s.raw = raw_.load(std::memory_order_relaxed);
  s.u_deg = u_deg_.load(std::memory_order_relaxed);
  return s;
}

std::string StickReader::TimingJsonMember() const {
  return rt::HistogramJsonMember("stick_event_to_publish_us", event_to_publish_);
}

}  // namespace cybercue::stick
