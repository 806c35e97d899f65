#include "cybercue/transport/lcm_bus.h"

#include <cstdio>

#include <lcm/lcm-cpp.hpp>

#include "cybercue/error.h"
#include "cybercue/transport/motion_source.h"
#include "lcm_codec.h"

namespace cybercue::transport {

struct LcmBus::Impl {
  explicit Impl(const std::string& url) : lcm(url) {}
  lcm::LCM lcm;
  StickHandler on_stick;
  std::function<void(const StateMsg&)> on_state;
  std::function<void(const SetpointsMsg&)> on_setpoints;
  std::function<void(const TimingMsg&)> on_timing;
  std::function<void(const SessionMsg&)> on_session;
  std::function<void(const StickInfoMsg&)> on_stick_info;
  std::function<void(const void*, int)> on_aircraft_motion;

  void Stick(const lcm::ReceiveBuffer* rb, const std::string&) {
    StickMsg m;
    const bool ok = Decode(rb->data, static_cast<int>(rb->data_size), m);
    on_stick(ok ? &m : nullptr, rb->data, static_cast<int>(rb->data_size));
  }
  void State(const lcm::ReceiveBuffer* rb, const std::string&) {
    StateMsg m;
    if (Decode(rb->data, static_cast<int>(rb->data_size), m)) on_state(m);
  }
  void Setpoints(const lcm::ReceiveBuffer* rb, const std::string&) {
    SetpointsMsg m;
    if (Decode(rb->data, static_cast<int>(rb->data_size), m)) on_setpoints(m);
  }
  void Timing(const lcm::ReceiveBuffer* rb, const std::string&) {
    TimingMsg m;
    if (Decode(rb->data, static_cast<int>(rb->data_size), m)) on_timing(m);
  }
  void Session(const lcm::ReceiveBuffer* rb, const std::string&) {
    SessionMsg m;
    if (Decode(rb->data, static_cast<int>(rb->data_size), m)) on_session(m);
  }
  void StickInfo(const lcm::ReceiveBuffer* rb, const std::string&) {
    StickInfoMsg m;
    if (Decode(rb->data, static_cast<int>(rb->data_size), m)) on_stick_info(m);
  }
  void AircraftMotion(const lcm::ReceiveBuffer* rb, const std::string&) {
    on_aircraft_motion(rb->data, static_cast<int>(rb->data_size));
  }
};

LcmBus::LcmBus(const std::string& url, const std::string& flag) {
  // Check the provider first: LCM would print its own line for an unknown one.
  if (!url.empty()) {
    const auto sep = url.find("://");
    const std::string provider = sep == std::string::npos ? std::string() : url.substr(0, sep);
    if (provider != "udpm" && provider != "memq" && provider != "file" && provider != "tcpq")
      throw InputError(flag + " " + url + ": not an LCM URL (expected udpm://, memq://, file:// or tcpq://)");
  }
  private_ = url.rfind("memq://", 0) == 0 || url.rfind("file://", 0) == 0;
  impl_ = std::make_unique<Impl>(url);
  if (!impl_->lcm.good())
    throw InputError(flag + " " + (url.empty() ? std::string("(default)") : url) + ": LCM cannot open this URL");
}
LcmBus::~LcmBus() = default;

template <typename M>
static int PublishMsg(lcm::LCM& lc, const char* ch, const M& m) {
  const auto l = lcm_codec::ToLcm(m);
  return lc.publish(ch, &l);
}
int LcmBus::Publish(const StickMsg& m) { return PublishMsg(impl_->lcm, kStickChannel, m); }
int LcmBus::Publish(const StateMsg& m) { return PublishMsg(impl_->lcm, kStateChannel, m); }
int LcmBus::Publish(const SetpointsMsg& m) { return PublishMsg(impl_->lcm, kSetpointsChannel, m); }
int LcmBus::Publish(const TimingMsg& m) { return PublishMsg(impl_->lcm, kTimingChannel, m); }
int LcmBus::Publish(const SessionMsg& m) { return PublishMsg(impl_->lcm, kSessionChannel, m); }
int LcmBus::Publish(const StickInfoMsg& m) { return PublishMsg(impl_->lcm, kStickInfoChannel, m); }
int LcmBus::PublishRaw(const char* channel, const void* data, int size) {
  return impl_->lcm.publish(channel, data, static_cast<unsigned int>(size));
}

void LcmBus::SubscribeStick(StickHandler h) {
  impl_->on_stick = std::move(h);
  impl_->lcm.subscribe(kStickChannel, &Impl::Stick, impl_.get());
}
void LcmBus::SubscribeState(std::function<void(const StateMsg&)> h) {
  impl_->on_state = std::move(h);
  impl_->lcm.subscribe(kStateChannel, &Impl::State, impl_.get());
}
void LcmBus::SubscribeSetpoints(std::function<void(const SetpointsMsg&)> h) {
  impl_->on_setpoints = std::move(h);
  impl_->lcm.subscribe(kSetpointsChannel, &Impl::Setpoints, impl_.get());
}
void LcmBus::SubscribeTiming(std::function<void(const TimingMsg&)> h) {
  impl_->on_timing = std::move(h);
  impl_->lcm.subscribe(kTimingChannel, &Impl::Timing, impl_.get());
}
void LcmBus::SubscribeSession(std::function<void(const SessionMsg&)> h) {
  impl_->on_session = std::move(h);
  impl_->lcm.subscribe(kSessionChannel, &Impl::Session, impl_.get());
}
void LcmBus::SubscribeStickInfo(std::function<void(const StickInfoMsg&)> h) {
  impl_->on_stick_info = std::move(h);
  impl_->lcm.subscribe(kStickInfoChannel, &Impl::StickInfo, impl_.get());
}
void LcmBus::SubscribeAircraftMotion(std::function<void(const void* data, int size)> h) {
  impl_->on_aircraft_motion = std::move(h);
  impl_->lcm.subscribe(kAircraftMotionChannel, &Impl::AircraftMotion, impl_.get());
}
int LcmBus::Fileno() { return impl_->lcm.getFileno(); }
int LcmBus::Handle(int timeout_ms) { return impl_->lcm.handleTimeout(timeout_ms); }

struct LcmLogWriter::Impl {
  explicit Impl(const std::string& path) : log(path, "w") {}
  lcm::LogFile log;
};

LcmLogWriter::LcmLogWriter(const std::string& path) {
  impl_ = std::make_unique<Impl>(path);
  if (!impl_->log.good()) throw InputError("--log " + path + ": cannot create the LCM log file");
}
LcmLogWriter::~LcmLogWriter() {
  if (impl_) Flush();
}

void LcmLogWriter::Write(const char* channel, int64_t utime, const void* data, int size) {
  lcm::LogEvent ev;
  ev.eventnum = events_;
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = size;
  ev.data = const_cast<void*>(data);
  impl_->log.writeEvent(&ev);
  ++events_;
}

void LcmLogWriter::Flush() {
  if (std::FILE* f = impl_->log.getFilePtr()) std::fflush(f);
}

std::vector<LogEvent> ReadLcmLog(const std::string& path) {
  lcm::LogFile lf(path, "r");
  if (!lf.good()) throw InputError(path + ": cannot open as an LCM log");
  std::vector<LogEvent> out;
  while (const lcm::LogEvent* ev = lf.readNextEvent()) {
    LogEvent e;
    e.eventnum = ev->eventnum;
    e.utime = ev->timestamp;
    e.channel = ev->channel;
    const auto* p = static_cast<const uint8_t*>(ev->data);
    e.data.assign(p, p + ev->datalen);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace cybercue::transport
