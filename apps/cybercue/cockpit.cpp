// cybercue cockpit: the pilot station. A separate process on the LCM bus that
// shows the compensatory display of the seed's Fig. 5 (display/) from
// CYBERCUE_STATE, the session's countdown/score/text from CYBERCUE_SESSION and
// the host's fault and stick bits from CYBERCUE_SETPOINTS, and reads the
// pilot's stick (stick/) and publishes it on CYBERCUE_STICK. The host stays
// headless: no display or device code goes into it.
//
// Threads:
//   main     the render loop, once per vsync (or paced to the display's
//            refresh when the renderer cannot wait for vsync): reads the
//            NEWEST state (a seqlock, no queue), draws, presents.
//   receiver handles LCM (state, setpoints, session) into display::CockpitLink,
//            stamping each message's CLOCK_MONOTONIC arrival.
//   stick    stick::StickReader's own thread (>= 500 Hz), publishing from its
//            callback (unless --no-stick).
#include <signal.h>
#include <time.h>

#include <SDL.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "command.h"
#include "cybercue/display/cockpit_link.h"
#include "cybercue/display/cockpit_loop.h"
#include "cybercue/display/compensatory_display.h"
#include "cybercue/display/window.h"
#include "cybercue/error.h"
#include "cybercue/io/csv.h"
#include "cybercue/rt/rt_loop.h"
#include "cybercue/rt/timing_stats.h"
#include "cybercue/transport/dds_stick.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"
#if defined(HAVE_CYBERCUE_HOST) && __has_include("cybercue/host/host_loop.h")
#define CYBERCUE_COCKPIT_FAULT_NAMES 1
#include "cybercue/host/host_loop.h"
#endif
#if defined(HAVE_CYBERCUE_STICK) && __has_include("cybercue/stick/stick_reader.h")
#define CYBERCUE_COCKPIT_STICK 1
#include "cybercue/stick/calibration.h"
#include "cybercue/stick/stick_profile.h"
#include "cybercue/stick/stick_provenance.h"
#include "cybercue/stick/stick_reader.h"
#endif

namespace cybercue::app {
namespace {

constexpr const char* kDefaultLcmUrl = "udpm://239.255.76.67:7667?ttl=0";  // the host's default

struct CockpitOptions {
  std::string lcm_url = kDefaultLcmUrl;
  std::string stick_profile;
  bool no_stick = false;
  bool dds = false;
  std::string dds_security;
  std::string dds_identity = "cockpit";
  int dds_domain = 0;
  bool dds_loopback = false;
  bool fullscreen = false;
  int display = -1;
  int width = 1280, height = 1024;
  std::string timing_out;
  double duration = -1.0;  // s; < 0: until a signal or the window closes
  int64_t frames = -1;     // < 0: no limit
  std::string screenshot;
  bool software = false;
  // --calibrate
  bool calibrate = false;
  std::string out;
  std::string calibrate_device;
  int calibrate_axis = -1;
  double calibrate_gain_deg = 10.0;
};

std::atomic<int> g_signal{0};
extern "C" void OnCockpitSignal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }

// Names the host's fault codes on the warning (host::FaultName).
display::FaultNameFn FaultNames() {
#ifdef CYBERCUE_COCKPIT_FAULT_NAMES
  return [](int32_t code) { return host::FaultName(static_cast<host::FaultCode>(code)); };
#else
  return nullptr;
#endif
}

void CheckWritable(const std::string& flag, const std::string& path) {
  if (path.empty()) return;
  try {
    io::AtomicFile probe(path);  // throws naming the file; removes its temporary
  } catch (const InputError& e) {
    throw InputError(flag + " " + e.what());
  }
}

void Say(const char* fmt, const char* arg = "") {
  std::fprintf(stderr, "cybercue cockpit: ");
  std::fprintf(stderr, fmt, arg);
  std::fputc('\n', stderr);
}

int RunCalibration(const CockpitOptions& o) {
#ifdef CYBERCUE_COCKPIT_STICK
  if (o.out.empty()) throw InputError("--calibrate: needs --out stick.yaml (where the profile is written)");
  stick::CalibrationOptions c;
  c.device = o.calibrate_device;
  c.axis = o.calibrate_axis;
  c.gain_deg = o.calibrate_gain_deg;
  stick::CalibrateToFile(c, o.out, std::cin, stdout);
  return 0;
#else
  (void)o;
  throw InputError("--calibrate: this cybercue was built without the stick library (src/stick)");
#endif
}

// The flags that need no file or device, checked before anything starts.
void CheckCockpitFlags(const CockpitOptions& o) {
  if (!o.out.empty()) throw InputError("--out: only with --calibrate");
  if (o.duration != -1.0 && !(o.duration > 0.0 && std::isfinite(o.duration)))
    throw InputError("--duration " + std::to_string(o.duration) + ": must be > 0 s");
  if (o.frames != -1 && o.frames < 1) throw InputError("--frames " + std::to_string(o.frames) + ": must be >= 1");
  if (o.no_stick && !o.stick_profile.empty()) throw InputError("--stick-profile: not with --no-stick");
}

display::WindowOptions WindowOptionsOf(const CockpitOptions& o) {
  display::WindowOptions wo;
  wo.fullscreen = o.fullscreen;
  wo.display = o.display;
  wo.width = o.width;
  wo.height = o.height;
  wo.software = o.software;
  return wo;
}

#ifdef CYBERCUE_COCKPIT_STICK
// The stick to fly (unless --no-stick): its profile is needed.
stick::StickProfile LoadCockpitProfile(const CockpitOptions& o) {
  stick::StickProfile profile;
  if (!o.no_stick) {
    if (o.stick_profile.empty())
      throw InputError(
          "--stick-profile: needed to fly (make one with --calibrate --out stick.yaml), or --no-stick for the display "
          "alone");
    profile = stick::LoadStickProfile(o.stick_profile);
  }
  return profile;
}

// The stick (unless --no-stick): its own thread, publishing each sample on
// CYBERCUE_STICK (or, with --dds, rt/cybercue/stick) from the reader's
// callback, and who publishes it (device, GUID, profile hash) on
// CYBERCUE_STICK_INFO, for the session's manifest. Members are declared in
// the order they start (so stop in reverse).
struct CockpitStick {
  std::atomic<int64_t> publish_errors{0};
  std::unique_ptr<stick::StickReader> reader;
  std::unique_ptr<transport::DdsStickWriter> dds;
  std::unique_ptr<stick::StickInfoBeacon> info;
  // The status line's refresh (before_frame).
  int64_t next_status = 0;
  int32_t was_state = -1;
};

void StartStick(const CockpitOptions& o, const stick::StickProfile& profile, transport::LcmBus& bus, CockpitStick& s) {
  // --dds: the stick goes out on rt/cybercue/stick over Fast DDS with DDS
  // Security under the cockpit's identity (docs/dds-security.md), not on LCM.
  if (o.dds) {
    if (o.no_stick) throw InputError("--dds: publishes the stick; not with --no-stick");
    if (o.dds_security.empty())
      throw InputError("--dds: needs --dds-security DIR (made by scripts/make-dds-security.sh, docs/dds-security.md)");
    transport::DdsStickOptions so;
    so.domain = o.dds_domain;
    so.loopback_only = o.dds_loopback;
    so.security = transport::DdsSecurity::FromDir(o.dds_security, o.dds_identity);
    s.dds = std::make_unique<transport::DdsStickWriter>(so);
  } else if (!o.dds_security.empty()) {
    throw InputError("--dds-security: only with --dds");
  }
  if (!o.no_stick) {
    s.reader = std::make_unique<stick::StickReader>(profile, [&s, &bus](const transport::StickMsg& m) {
      const bool ok = s.dds ? s.dds->Publish(m) : bus.Publish(m) == 0;
      if (!ok) s.publish_errors.fetch_add(1, std::memory_order_relaxed);
    });
    for (const auto& w : s.reader->Start()) Say("warning: %s", w.c_str());  // InputError: no such joystick
    Say("%s", s.reader->status().Text().c_str());
  }
  if (s.reader)
    s.info = std::make_unique<stick::StickInfoBeacon>(
        [&s, hash = stick::ProfileHash(profile.file)] { return stick::CockpitStickInfo(*s.reader, hash); },
        [&bus](const transport::StickInfoMsg& m) { bus.Publish(m); });
}

// The stick's status line (its strings sit behind the reader's mutex):
// refreshed ten times a second, outside the timed draw.
void StickStatusHook(CockpitStick& s, display::CockpitLoopHooks& hooks) {
  s.next_status = rt::MonotonicNs();
  s.was_state = -1;
  if (s.reader)
    hooks.before_frame = [&s](display::DisplayModel& m, int64_t now) {
      if (now < s.next_status) return;
      s.next_status += 100'000'000;
      const auto st = s.reader->status();
      display::SetText(m.stick_text, st.Text().c_str());
      m.stick_warning = st.state != stick::StickState::kConnected;
      if (static_cast<int32_t>(st.state) != s.was_state) {
        s.was_state = static_cast<int32_t>(st.state);
        Say("%s", st.Text().c_str());
      }
    };
}

// Stops the reader; its timing JSON member and its part of the timing line.
void StopStick(CockpitStick& s, std::string& member, std::string& line) {
  if (!s.reader) return;
  s.reader->Stop();
  const auto st = s.reader->status();
  const auto& h = s.reader->event_to_publish();
  member = s.reader->TimingJsonMember();
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "; stick event->publish us p50 %.1f p99 %.1f max %.1f over %lld events; %lld messages (%lld "
                "invalid), %lld unplugs, %lld LCM errors",
                h.PercentileUs(0.5), h.PercentileUs(0.99), h.max_us(), static_cast<long long>(h.count()),
                static_cast<long long>(st.published), static_cast<long long>(st.invalid_published),
                static_cast<long long>(st.unplugs), static_cast<long long>(s.publish_errors.load()));
  line = buf;
}
#endif

// --screenshot: the last frame again (same model, so the same pixels), read
// back before it is presented.
void SaveScreenshot(display::Window& win, const display::CockpitLoopStats& stats, const std::string& path) {
  int w = 0, h = 0;
  win.OutputSize(w, h);
  display::DrawFrame(win.renderer(), stats.model, w, h);
  display::SaveRendererBmp(win.renderer(), w, h, path);
  SDL_RenderPresent(win.renderer());
}

int RunCockpit(const CockpitOptions& o) {
  if (o.calibrate) return RunCalibration(o);
  // ---- Validate everything before anything starts or is written. ----
  CheckCockpitFlags(o);
#ifdef CYBERCUE_COCKPIT_STICK
  const stick::StickProfile profile = LoadCockpitProfile(o);
#else
  if (!o.no_stick)
    throw InputError(
        "stick: this cybercue was built without the stick library (src/stick); use --no-stick for the display alone");
#endif
  CheckWritable("--timing-out", o.timing_out);
  CheckWritable("--screenshot", o.screenshot);

  transport::LcmBus bus(o.lcm_url);
  SDL_SetHint(SDL_HINT_NO_SIGNAL_HANDLERS, "1");  // ours below: SIGINT/SIGTERM end the loop
  display::Window win(WindowOptionsOf(o));        // InputError when the display cannot be opened
#ifdef CYBERCUE_COCKPIT_STICK
  CockpitStick stick_out;
  StartStick(o, profile, bus, stick_out);
#endif

  // ---- Receiver: LCM -> CockpitLink, newest values only. ----
  display::CockpitLink link;
  bus.SubscribeState([&](const transport::StateMsg& m) { link.OnState(m, rt::MonotonicNs()); });
  bus.SubscribeSetpoints([&](const transport::SetpointsMsg& m) { link.OnSetpoints(m, rt::MonotonicNs()); });
  bus.SubscribeSession([&](const transport::SessionMsg& m) { link.OnSession(m, rt::MonotonicNs()); });
  std::atomic<bool> rx_stop{false};
  std::thread rx([&] {
    while (!rx_stop.load(std::memory_order_relaxed))
      if (bus.Handle(50) < 0) {
        Say("WARNING: LCM receive failed; no more state, setpoints or session messages");
        break;
      }
  });

  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = OnCockpitSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  // ---- The render loop (display::RunCockpitLoop). ----
  display::CockpitLoopHooks hooks;
  hooks.say = [](const char* line) { Say("%s", line); };
  if (o.no_stick)
    hooks.before_frame = [](display::DisplayModel& m, int64_t) {
      display::SetText(m.stick_text, "display only (--no-stick)");
    };
#ifdef CYBERCUE_COCKPIT_STICK
  StickStatusHook(stick_out, hooks);
#endif
  display::CockpitLoopOptions lo;
  lo.duration_s = o.duration;
  lo.frames = o.frames;
  display::CockpitLoopStats stats = display::RunCockpitLoop(win, link, FaultNames(), lo, hooks, g_signal);

  // ---- Shutdown. ----
  std::string stick_member, stick_line;
#ifdef CYBERCUE_COCKPIT_STICK
  StopStick(stick_out, stick_member, stick_line);
#endif
  rx_stop.store(true);
  rx.join();
  const display::LinkSnapshot last = link.Read(rt::MonotonicNs());
  if (!o.screenshot.empty()) SaveScreenshot(win, stats, o.screenshot);

  Say("%s", display::CockpitTimingLine(stats, last, stick_line).c_str());
  if (!o.timing_out.empty())
    io::WriteTextFile(o.timing_out, display::CockpitTimingJson(stats, win, last, stick_member));
  return 0;
}

Registrar cockpit_command{
    "cockpit",
    "The pilot station: the compensatory display (Fig. 5) from CYBERCUE_STATE in an SDL2 window, and the "
    "stick published on CYBERCUE_STICK",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<CockpitOptions>();
      sub.add_option("--lcm-url", o->lcm_url,
                     std::string("LCM provider URL (default ") + kDefaultLcmUrl + ", the host's)");
      sub.add_option("--stick-profile", o->stick_profile, "Stick profile YAML (device, axis, gain, calibration)");
      sub.add_flag("--no-stick", o->no_stick, "The display alone (an operator's screen, a second monitor)");
      sub.add_flag(
          "--dds", o->dds,
          "Publish the stick on rt/cybercue/stick over Fast DDS with DDS Security instead of LCM (host --stick dds)");
      sub.add_option("--dds-security", o->dds_security, "With --dds: folder made by scripts/make-dds-security.sh");
      sub.add_option("--dds-identity", o->dds_identity,
                     "With --dds: identity name in --dds-security (default cockpit)");
      sub.add_option("--dds-domain", o->dds_domain, "With --dds: DDS domain id (default 0)");
      sub.add_flag("--dds-loopback", o->dds_loopback, "With --dds: UDPv4 on 127.0.0.1 only");
      sub.add_flag("--fullscreen", o->fullscreen, "Full screen (desktop resolution) on the chosen display");
      sub.add_option("--display", o->display, "SDL display index for the window (default: SDL's choice)");
      sub.add_option("--width", o->width, "Window width, pixels, when not full screen (default 1280)");
      sub.add_option("--height", o->height, "Window height, pixels, when not full screen (default 1024)");
      sub.add_option("--timing-out", o->timing_out,
                     "Timing summary JSON (state->present, frame period, missed vsyncs, render CPU, stick)");
      sub.add_option("--duration", o->duration,
                     "Exit after this many seconds (default: run until Ctrl-C or the window closes)");
      sub.add_option("--frames", o->frames, "Exit after this many frames");
      sub.add_option("--screenshot", o->screenshot, "At exit, save the last frame as a BMP");
      sub.add_flag("--software", o->software, "Use SDL's software renderer even when an accelerated one exists");
      sub.add_flag("--calibrate", o->calibrate, "Walk through the stick's centre and full deflections and write --out");
      sub.add_option("--out", o->out, "With --calibrate: the stick profile YAML to write");
      sub.add_option("--calibrate-device", o->calibrate_device,
                     "With --calibrate: device name substring or SDL GUID (default: the first joystick)");
      sub.add_option("--calibrate-axis", o->calibrate_axis,
                     "With --calibrate: axis index (default: the one moved most)");
      sub.add_option("--calibrate-gain-deg", o->calibrate_gain_deg,
                     "With --calibrate: degrees of u per full deflection (default 10)");
      return [o] { return RunCockpit(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
