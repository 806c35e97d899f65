// The host's platform outputs (platform_outputs.h): the Moog driver and link,
// and the serial/UDP rig outputs, fed by the host's tick.
#include "cybercue/host/platform_outputs.h"

#include <cmath>
#include <cstdio>

#include "cybercue/drivers/moog_driver.h"
#include "cybercue/drivers/platform_url.h"
#include "cybercue/drivers/rig_output.h"
#include "cybercue/error.h"
#include "cybercue/io/json.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/units.h"

namespace cybercue::host {
namespace {

using drivers::DriverFault;
using drivers::DriverState;
namespace moog = drivers::moog;

// A base reporting a FAULT state has parked itself when its reported pose is
// within these of settled (cybercue frame: 0.2286 m below neutral, level).
constexpr double kSettledTolM = 0.005;    // m
constexpr double kSettledTolRad = 0.005;  // rad

FaultCode ToHostFault(DriverFault f) noexcept {
  switch (f) {
    case DriverFault::kNone:
      return FaultCode::kNone;
    case DriverFault::kPlatformFault:
      return FaultCode::kPlatformFault;
    case DriverFault::kFeedbackLost:
      return FaultCode::kPlatformFeedbackLost;
    case DriverFault::kEngageTimeout:
      return FaultCode::kPlatformEngageTimeout;
  }
  return FaultCode::kPlatformFault;
}

std::string Hex(uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04x", v);
  return b;
}

// The fault bits the public sources name, for the report.
std::string FaultBits(uint32_t w) {
  std::string s;
  const std::pair<uint32_t, const char*> bits[] = {{moog::kFaultEstop, "ESTOP"},
                                                   {moog::kFaultCmdRange, "CMD_RANGE_ERR"},
                                                   {moog::kFaultWatchdog, "WATCHDOG"},
                                                   {moog::kFaultComm, "COMM"},
                                                   {moog::kFaultEnvelope, "ENVELOPE"}};
  for (const auto& [b, name] : bits)
    if (w & b) s += (s.empty() ? "" : "|") + std::string(name);
  return s.empty() ? Hex(w) : Hex(w) + " " + s;
}

}  // namespace

struct PlatformOutputs::Base {
  std::string url;
  moog::Heave heave = moog::Heave::kE16;
  std::unique_ptr<drivers::MoogDriver> driver;
  std::unique_ptr<drivers::MoogLink> link;
  bool engage_sent = false, park_sent = false;
  bool fault_reported = false;
  int64_t fault_ns = -1;  // CLOCK_MONOTONIC of the driver's fault (or the operator's DISABLE)
  int64_t resets_sent = 0;
  BaseRow last;  // the newest feedback, as a CSV row
  std::vector<BaseRow> rows;
};

void PlatformOutputParams::Validate() const {
  auto positive = [](double v, const char* flag) {
    if (!(v > 0.0 && std::isfinite(v))) throw InputError(std::string(flag) + ": must be > 0 s and finite");
  };
  positive(engage_timeout_s, "--platform-engage-timeout-s");
  positive(park_timeout_s, "--platform-park-timeout-s");
  positive(feedback_timeout_s, "--platform-feedback-timeout-s");
}

PlatformOutputs::PlatformOutputs(const std::vector<std::string>& urls, const platform::PlatformConfig& plat, double dt,
                                 const PlatformOutputParams& p)
    : p_(p) {
  p.Validate();
  for (const auto& text : urls) {
    const drivers::PlatformUrl u = drivers::ParsePlatformUrl(text);
    if (u.kind == drivers::PlatformUrl::Kind::kMoog) {
      if (static_cast<int>(bases_.size()) >= kMaxBases)
        throw InputError("--platform-out '" + text + "': at most " + std::to_string(kMaxBases) +
                         " moog6dof2000e:// outputs");
      platform::RequireDriverLimits(plat, "moog6dof2000e://");
      auto b = std::make_unique<Base>();
      b->url = text;
      b->heave = u.heave;
      drivers::DriverParams dp;
      dp.heave = u.heave;
      dp.limits = plat.limits;
      dp.dt = dt;
      dp.engage_timeout_s = p.engage_timeout_s;
      dp.park_timeout_s = p.park_timeout_s;
      dp.feedback_timeout_s = p.feedback_timeout_s;
      b->driver = std::make_unique<drivers::MoogDriver>(dp);
      drivers::LinkParams lp;
      lp.addr = u.addr;
      lp.port = u.port;
      lp.bind_port = u.bind_port;
      lp.tick_dt = dt;
      lp.heave = u.heave;
      lp.limits = plat.limits;
      try {
        b->link = std::make_unique<drivers::MoogLink>(lp);
      } catch (const InputError& e) {
        throw InputError("--platform-out '" + text + "': " + e.what());
      }
      bases_.push_back(std::move(b));
    } else {
      rigs_.push_back(std::make_unique<drivers::RigOutput>(u, plat, dt));
      rig_urls_.push_back(text);
    }
  }
}

PlatformOutputs::~PlatformOutputs() { Stop(); }

void PlatformOutputs::Start() {
  for (auto& b : bases_) b->link->Start();
  for (auto& r : rigs_) r->Start();
}

std::vector<std::string> PlatformOutputs::SetThreadsFifo(int priority) {
  std::vector<std::string> w;
  auto set = [&](unsigned long h) {
    if (auto e = rt::SetThreadFifo(h, priority); !e.empty()) w.push_back(e);
  };
  for (auto& b : bases_) set(b->link->native_handle());
  for (auto& r : rigs_) set(r->native_handle());
  return w;
}

void PlatformOutputs::Stop() {
  for (auto& b : bases_)
    if (b->link) b->link->Stop();
  for (auto& r : rigs_) r->Stop();
}

void PlatformOutputs::ReserveRows(size_t n) {
  for (auto& b : bases_) b->rows.reserve(n);
}

bool PlatformOutputs::ready() const noexcept {
  for (const auto& b : bases_)
    if (b->driver->state() != DriverState::kEngaged) return false;
  return true;
}

bool PlatformOutputs::done(int64_t now_ns) const noexcept {
  const int64_t wait_ns = std::llround(p_.park_timeout_s * 1e9);
  for (const auto& b : bases_) {
    const auto& d = *b->driver;
    switch (d.state()) {
      case DriverState::kIdle:
      case DriverState::kParked:
      case DriverState::kDisabled:
        break;
      case DriverState::kFault: {
        // A base in FAULT parks itself and stays latched: done once it reports
        // IDLE or a settled pose, or the bounded wait is over.
        if (b->fault_ns >= 0 && now_ns - b->fault_ns > wait_ns) break;
        if (!d.has_feedback()) return false;
        const auto& f = d.last_feedback();
        if (f.state() == moog::State::kIdle) break;
        if (!moog::IsFault(f.state())) return false;
        const washout::Pose q = moog::PoseFromDof(f.dof, b->heave);
        washout::Pose settled = washout::Pose::Zero();
        settled[washout::kZ] = -moog::kE11NeutralHeave;
        for (int i = 0; i < 6; ++i)
          if (std::abs(q[i] - settled[i]) > (i < 3 ? kSettledTolM : kSettledTolRad)) return false;
        break;
      }
      default:
        return false;  // engaging, engaged, parking, resetting
    }
  }
  return true;
}

FaultCode PlatformOutputs::Tick(int64_t now_ns, int64_t utime, int64_t seq, HostState state, const double* pose,
                                const double* legs, bool row_kept) noexcept {
  const int op = request_.exchange(0, std::memory_order_relaxed);
  FaultCode out = FaultCode::kNone;
  n_fb_ = 0;
  const bool parking = state == HostState::kParking || state == HostState::kFault || state == HostState::kFaulted;
  for (size_t i = 0; i < bases_.size(); ++i) {
    Base& b = *bases_[i];
    drivers::MoogDriver& d = *b.driver;
    drivers::FeedbackRecord fb;
    const bool got = b.link->PopNewest(fb);
    drivers::Request r = drivers::Request::kNone;
    if (op == 2) {
      r = drivers::Request::kEmergencyDisable;
    } else if (op == 1) {
      r = drivers::Request::kReset;
    } else if (parking && !b.park_sent && b.engage_sent) {
      r = drivers::Request::kPark;
      b.park_sent = true;
    } else if (state == HostState::kEngaging && !b.engage_sent) {
      r = drivers::Request::kEngage;
      b.engage_sent = true;
    }
    if (r == drivers::Request::kReset && d.state() == DriverState::kFault && d.has_feedback() &&
        d.last_feedback().state() == moog::State::kFault2)
      ++b.resets_sent;
    // While the host engages, a base that is already ENGAGED holds neutral:
    // the host's own ramp (settled -> neutral) is not the base's to fly.
    washout::Pose sp = washout::Pose::Zero();
    if (state != HostState::kEngaging)
      for (int k = 0; k < 6; ++k) sp[k] = pose[k];
    b.link->Push(d.Step(now_ns, r, sp, got ? &fb : nullptr));
    if (d.state() == DriverState::kDisabled && !b.fault_reported) {
      disabled_by_operator_ = true;
      b.fault_reported = true;
      b.fault_ns = now_ns;
      out = FaultCode::kPlatformFault;
    }
    if (d.fault() != DriverFault::kNone && !b.fault_reported) {
      b.fault_reported = true;
      b.fault_ns = now_ns;
      out = ToHostFault(d.fault());
    }
    if (got) {
      const washout::Pose q = moog::PoseFromDof(fb.packet.dof, b.heave);
      b.last.state = static_cast<int32_t>(fb.packet.state());
      b.last.fault = fb.packet.fault;
      for (int k = 0; k < 6; ++k) b.last.pose[k] = q[k];
      transport::PlatformFeedbackMsg& m = fb_[n_fb_++];
      m.utime = utime;
      m.seq = seq;
      m.arrival_utime = utime - (now_ns - fb.arrival_ns) / 1000;
      m.output = static_cast<int32_t>(i);
      m.state = b.last.state;
      m.state_word = fb.packet.state_word;
      m.fault_word = fb.packet.fault;
      m.io_word = fb.packet.io;
      for (int k = 0; k < 6; ++k) m.pose[k] = k < 3 ? q[k] : q[k] * kRadToDeg;
      const moog::Dof& w = fb.packet.dof;
      const double dof[6] = {w.roll, w.pitch, w.heave, w.surge, w.yaw, w.lateral};
      for (int k = 0; k < 6; ++k) m.dof[k] = dof[k];
      m.driver_state = static_cast<int32_t>(d.state());
      m.driver_fault = static_cast<int32_t>(d.fault());
    }
    if (row_kept && b.rows.size() < b.rows.capacity()) b.rows.push_back(b.last);
  }
  drivers::RigSample s;
  s.t_ns = now_ns;
  for (int k = 0; k < 6; ++k) {
    s.legs[k] = legs[k];
    s.pose[k] = pose[k];
  }
  for (auto& rig : rigs_) rig->Push(s);
  return out;
}

io::ExtraColumns PlatformOutputs::Columns() const {
  io::ExtraColumns c;
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (size_t i = 0; i < bases_.size(); ++i) {
    const std::string pre = i == 0 ? "base_" : "base" + std::to_string(i + 1) + "_";
    const auto& rows = bases_[i]->rows;
    std::vector<double> st(rows.size()), fw(rows.size());
    std::vector<std::vector<double>> q(6, std::vector<double>(rows.size()));
    for (size_t k = 0; k < rows.size(); ++k) {
      st[k] = rows[k].state;
      fw[k] = static_cast<double>(rows[k].fault);
      for (int a = 0; a < 6; ++a) q[a][k] = a < 3 ? rows[k].pose[a] : rows[k].pose[a] * kRadToDeg;
    }
    c.names.push_back(pre + "state");
    c.values.push_back(std::move(st));
    c.names.push_back(pre + "fault");
    c.values.push_back(std::move(fw));
    for (int a = 0; a < 6; ++a) {
      c.names.push_back(pre + axes[a]);
      c.values.push_back(std::move(q[a]));
    }
  }
  return c;
}

std::vector<std::string> PlatformOutputs::Report() const {
  std::vector<std::string> lines;
  for (const auto& bp : bases_) {
    const Base& b = *bp;
    const auto& d = *b.driver;
    const auto c = b.link->counts();
    std::string s = "platform " + b.url + ": driver " + drivers::DriverStateName(d.state());
    if (d.fault() != DriverFault::kNone) s += std::string(" (") + drivers::DriverFaultName(d.fault()) + ")";
    if (disabled_by_operator_ && d.state() == DriverState::kDisabled) s += " (DISABLE sent: operator emergency)";
    if (d.has_feedback()) {
      const auto& f = d.last_feedback();
      s += std::string(", base ") + moog::StateName(static_cast<uint32_t>(f.state()));
      if (f.fault != 0) s += " fault word " + FaultBits(f.fault);
      if (moog::IsFault(f.state()))
        s +=
            f.state() == moog::State::kFault2
                ? ": the base stays in FAULT_2 (latched; an operator RESET, SIGUSR1, clears it once the cause is fixed)"
                : ": the base stays in FAULT (latched; FAULT_1/3 are not reset by the host)";
    } else {
      s += ", no feedback from the base";
    }
    if (d.park_timed_out()) s += "; no IDLE within " + std::to_string(p_.park_timeout_s) + " s of PARK";
    s += "; commands sent " + std::to_string(c.sent) + ", feedback " + std::to_string(c.received) + ", undecodable " +
         std::to_string(c.undecodable) + ", clamped " + std::to_string(c.clamped) + ", send errors " +
         std::to_string(c.send_errors) + ", resets sent " + std::to_string(b.resets_sent) + ", resets refused " +
         std::to_string(d.resets_refused());
    lines.push_back(s);
  }
  for (size_t i = 0; i < rigs_.size(); ++i)
    lines.push_back("platform " + rig_urls_[i] + ": frames " + std::to_string(rigs_[i]->frames()) + ", write errors " +
                    std::to_string(rigs_[i]->write_errors()));
  return lines;
}

std::string PlatformOutputs::JsonMember() const {
  std::string s = "\"platform_outputs\": [";
  auto num = [](int64_t v) { return std::to_string(v); };
  bool first = true;
  for (const auto& bp : bases_) {
    const Base& b = *bp;
    const auto& d = *b.driver;
    const auto c = b.link->counts();
    s += std::string(first ? "" : ", ") + "{\"url\": " + io::JsonString(b.url) +
         ", \"driver_state\": " + io::JsonString(drivers::DriverStateName(d.state())) +
         ", \"driver_fault\": " + io::JsonString(drivers::DriverFaultName(d.fault())) + ", \"base_state\": " +
         (d.has_feedback() ? io::JsonString(moog::StateName(static_cast<uint32_t>(d.last_feedback().state())))
                           : std::string("null")) +
         ", \"base_fault_word\": " + num(d.has_feedback() ? d.last_feedback().fault : 0) +
         ", \"park_timed_out\": " + (d.park_timed_out() ? "true" : "false") + ", \"commands_sent\": " + num(c.sent) +
         ", \"feedback\": " + num(c.received) + ", \"undecodable\": " + num(c.undecodable) +
         ", \"clamped\": " + num(c.clamped) + ", \"send_errors\": " + num(c.send_errors) +
         ", \"resets_sent\": " + num(b.resets_sent) + ", \"resets_refused\": " + num(d.resets_refused()) + "}";
    first = false;
  }
  for (size_t i = 0; i < rigs_.size(); ++i) {
    s += std::string(first ? "" : ", ") + "{\"url\": " + io::JsonString(rig_urls_[i]) +
         ", \"frames\": " + num(rigs_[i]->frames()) + ", \"write_errors\": " + num(rigs_[i]->write_errors()) + "}";
    first = false;
  }
  return s + "]";
}

}  // namespace cybercue::host
