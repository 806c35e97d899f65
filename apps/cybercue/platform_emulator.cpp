// cybercue platform-emulator: an emulated motion base on a UDP port, speaking
// the base's side of a platform output's protocol (drivers/moog_emulator.h).
//   cybercue platform-emulator --kind moog6dof2000e --port P [--fault-at S] [--log FILE]
//       [--platform FILE] [--heave e11|e16] [--engage-time S] [--command-timeout S]
//       [--silence-at S] [--duration S]
// Runs until SIGINT/SIGTERM (or --duration). Bad input: one line, exit 1.
#include <atomic>
#include <csignal>
#include <string>

#include "command.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/drivers/moog_emulator.h"
#include "cybercue/error.h"

namespace cybercue::app {
namespace {

std::atomic<int> g_stop{0};
extern "C" void OnEmulatorSignal(int sig) { g_stop.store(sig); }

struct EmulatorOpts {
  std::string kind, platform, heave = "e16", log;
  int port = drivers::moog::kBasePort;
  double fault_at = -1.0, engage_time = 11.0, command_timeout = 0.2, silence_at = -1.0, duration = -1.0;
};

int RunEmulatorCommand(const EmulatorOpts& o) {
  if (o.kind != "moog6dof2000e")
    throw InputError("--kind '" + o.kind + "': unknown platform kind (expected moog6dof2000e)");
  if (o.port < 1 || o.port > 65535) throw InputError("--port " + std::to_string(o.port) + ": must be in [1, 65535]");
  drivers::EmulatorParams p;
  p.port = static_cast<uint16_t>(o.port);
  if (o.heave == "e11")
    p.heave = drivers::moog::Heave::kE11;
  else if (o.heave != "e16")
    throw InputError("--heave '" + o.heave + "': must be e11 or e16");
  const std::string file =
      o.platform.empty() ? config::DefaultConfigDir() + "/platform/moog-6dof2000e.yaml" : o.platform;
  const auto cfg = config::LoadPlatformConfig(file);
  platform::RequireDriverLimits(cfg, "platform-emulator");
  p.limits = cfg.limits;
  p.engage_time_s = o.engage_time;
  p.command_timeout_s = o.command_timeout;
  p.fault_at_s = o.fault_at;
  p.silence_at_s = o.silence_at;
  p.duration_s = o.duration;
  p.log_file = o.log;
  std::signal(SIGINT, OnEmulatorSignal);
  std::signal(SIGTERM, OnEmulatorSignal);
  return drivers::RunMoogEmulator(p, &g_stop);
}

Registrar platform_emulator_command{
    "platform-emulator", "An emulated motion base (Moog 6DOF2000E class) on a UDP port, for rehearsals and tests",
    [](CLI::App& sub) {
      auto o = std::make_shared<EmulatorOpts>();
      sub.add_option("--kind", o->kind, "Platform kind: moog6dof2000e")->required();
      sub.add_option("--port", o->port, "UDP port to serve (the base's: 991)");
      sub.add_option("--fault-at", o->fault_at, "Fault (FAULT_2, ESTOP) this many s after ENGAGED");
      sub.add_option("--log", o->log, "CSV of every command received");
      sub.add_option("--platform", o->platform,
                     "Platform file with envelope and velocity_max (default: moog-6dof2000e.yaml)");
      sub.add_option("--heave", o->heave, "Heave convention of the emulated firmware: e11 or e16");
      sub.add_option("--engage-time", o->engage_time, "s from ENGAGE to ENGAGED (real base: ~11)");
      sub.add_option("--command-timeout", o->command_timeout,
                     "s without a command from ENGAGE on before a COMM fault (assumed; not public)");
      sub.add_option("--silence-at", o->silence_at, "Stop sending feedback this many s after ENGAGED");
      sub.add_option("--duration", o->duration, "Exit after this many s (default: until a signal)");
      return [o]() -> int { return RunEmulatorCommand(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
