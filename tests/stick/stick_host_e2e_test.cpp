// End to end, in one process and in real time: a virtual joystick ->
// StickReader (profile with gain, inversion, deadband, asymmetric
// calibration) -> LCM (memq://) -> host::RunHost (live stick, 100 Hz) -> the
// run CSV. The known axis signal must come out as the run's u, mapped by the
// profile, one sample held per tick; unplugging the device must give the
// invalid bit and the host's fade to 0, and plugging it back must recover.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <SDL.h>
#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/io/csv.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/stick/stick_reader.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::stick {
namespace {

namespace st = transport::status;
// u goes deg (stick) -> rad (host) -> deg (CSV): a few ulps.
constexpr double kTol = 1e-9;                          // deg
constexpr auto kWaitGuard = std::chrono::seconds(20);  // hang guard, not a timing check

SDL_Joystick* AttachStick() {
  SDL_VirtualJoystickDesc d;
  SDL_zero(d);
  d.version = SDL_VIRTUAL_JOYSTICK_DESC_VERSION;
  d.type = SDL_JOYSTICK_TYPE_FLIGHT_STICK;
  d.naxes = 2;
  d.name = "e2e side-stick";
  const int index = SDL_JoystickAttachVirtualEx(&d);
  return index >= 0 ? SDL_JoystickOpen(index) : nullptr;
}

void DetachStick(SDL_Joystick* j) {
  const SDL_JoystickID id = SDL_JoystickInstanceID(j);
  for (int i = 0; i < SDL_NumJoysticks(); ++i)
    if (SDL_JoystickGetDeviceInstanceID(i) == id) SDL_JoystickDetachVirtual(i);
  SDL_JoystickClose(j);
}

TEST(StickToHost, AxisSignalReachesTheRunCsvAndUnplugFadesAndRecovers) {
  setenv("SDL_VIDEODRIVER", "dummy", 1);
  ASSERT_EQ(SDL_Init(SDL_INIT_JOYSTICK), 0) << SDL_GetError();
  SDL_Joystick* j = AttachStick();
  ASSERT_NE(j, nullptr) << SDL_GetError();

  // centre 1000, +20000 / -10000 raw to the ends, deadband 0.2 (rescaled),
  // inverted, 8 deg per full deflection.
  StickProfile prof;
  prof.device = "side-stick";
  prof.axis = 1;
  prof.invert = true;
  prof.gain_deg = 8.0;
  prof.deadband = 0.2;
  prof.centre = 1000;
  prof.min = -9000;
  prof.max = 21000;

  transport::LcmBus bus("memq://");
  StickReader reader(prof, [&](const transport::StickMsg& m) { bus.Publish(m); });

  // The known signal: raw levels, each set when the host has published the
  // state of run tick `at`, and u computed by hand from the header's equation.
  struct Level {
    int64_t at;
    int raw;
    double u;
  };
  const std::vector<Level> levels = {
      {10, 11000, -3.0},   // d 0.5 -> (0.5-0.2)/0.8 = 0.375, inverted, x8
      {40, -4000, 3.0},    // d -0.5
      {70, 32767, -8.0},   // clamped at max
      {100, -9000, 8.0},   // min
      {130, 2000, 0.0},    // d 0.05: inside the deadband
      {160, 13000, -4.0},  // d 0.6 -> 0.5
  };
  constexpr int64_t kUnplugAt = 200, kReplugAt = 300, kRunTicks = 420;
  const Level after_replug{kReplugAt, -4000, 3.0};

  std::mutex mu;
  std::vector<transport::StateMsg> states;
  std::atomic<int64_t> last_k{-1};
  host::HostIo io;
  io.bus = &bus;
  io.live_stick = true;
  io.state_sink = [&](const transport::StateMsg& m) {
    {
      std::lock_guard<std::mutex> lock(mu);
      states.push_back(m);
    }
    last_k.store(m.seq, std::memory_order_release);
    return true;
  };
  host::HostParams p;
  p.run_ticks = kRunTicks;
  p.platform_on = false;  // no engage ramp: the run starts at once
  // A stale timeout well above any stall of this shared machine (CI runs a
  // build beside the tests; ~200 ms stalls were seen), so that only the
  // unplug makes the stick stale; the 100 ms default is tested on a
  // synthetic clock (tests/rt/stick_guard_test.cpp). A short fade reaches 0
  // well before the replug: stale 0.5 s after the unplug, 0 by 0.6 s, replug
  // at 1.0 s.
  p.stick_guard.stale_timeout = 0.5;
  p.stick_guard.fade_time = 0.1;
  const host::RunSetup setup = host::ResolveRun("", "k1-w0.5");

  // The operator: moves the axis, unplugs, replugs -- keyed to run ticks.
  std::vector<int64_t> k_at_set;  // the newest published tick when each level was set
  std::atomic<bool> driver_ok{true};
  std::thread driver([&] {
    const auto wait_tick = [&](int64_t k) {
      const auto guard = std::chrono::steady_clock::now() + kWaitGuard;
      while (last_k.load(std::memory_order_acquire) < k) {
        if (std::chrono::steady_clock::now() > guard) return driver_ok = false, false;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      return true;
    };
    for (const Level& l : levels) {
      if (!wait_tick(l.at)) return;
      k_at_set.push_back(last_k.load());
      SDL_JoystickSetVirtualAxis(j, 1, static_cast<Sint16>(l.raw));
    }
    if (!wait_tick(kUnplugAt)) return;
    DetachStick(j);
    if (!wait_tick(kReplugAt)) return;
    j = AttachStick();
    k_at_set.push_back(last_k.load());
    SDL_JoystickSetVirtualAxis(j, 1, static_cast<Sint16>(after_replug.raw));
  });

  reader.Start();
  const host::HostResult r = host::RunHost(setup, p, io);
  driver.join();
  reader.Stop();
  ASSERT_TRUE(driver_ok) << "the host stopped publishing state";
  ASSERT_TRUE(r.completed) << host::FaultName(r.fault);
  EXPECT_EQ(r.fault, host::FaultCode::kNone);
  EXPECT_EQ(r.stick.foreign, 0);  // one stream, through the unplug
  EXPECT_GT(r.stick.invalid, 0);
  EXPECT_EQ(r.stick.guard.stale_events, 1);  // only the unplug
  EXPECT_EQ(reader.status().unplugs, 1);
  EXPECT_EQ(reader.status().replugs, 1);

  // The run CSV, as `cybercue host --csv` writes it, read back.
  cybercue::testing::TempDir dir;
  const std::string csv = dir / "run.csv";
  io::WriteRunCsv(csv, r.rows);
  const io::CsvTable t = io::ReadCsv(csv);
  const std::vector<double>& u = t.Column("u");
  const std::vector<double>& tt = t.Column("t");
  ASSERT_EQ(u.size(), static_cast<size_t>(kRunTicks));
  for (size_t k = 0; k < tt.size(); ++k) ASSERT_NEAR(tt[k], 0.01 * static_cast<double>(k), 1e-12) << k;

  std::vector<transport::StateMsg> sm;
  {
    std::lock_guard<std::mutex> lock(mu);
    sm = states;
  }
  ASSERT_EQ(sm.size(), static_cast<size_t>(kRunTicks));
  for (size_t k = 0; k < sm.size(); ++k) ASSERT_EQ(sm[k].seq, static_cast<int64_t>(k));

  // The first row where the unplug shows (the invalid bit).
  int64_t k_invalid = -1;
  for (const auto& m : sm)
    if (m.status & st::kStickInvalid) {
      k_invalid = m.seq;
      break;
    }
  ASSERT_GT(k_invalid, kUnplugAt - 1);

  // 1. Before the unplug every row holds one mapped level exactly, and the
  //    levels follow in order: the profile's gain, inversion and deadband.
  //    (The virtual axis starts at raw 0: d = -0.1, in the deadband: u = 0.)
  std::vector<double> expect_seq = {0.0};
  for (const Level& l : levels) expect_seq.push_back(l.u);
  std::vector<double> seen;
  std::vector<int64_t> first_row;  // where each seen value first appears
  for (int64_t k = 0; k < k_invalid; ++k) {
    const double v = u[static_cast<size_t>(k)];
    bool is_level = false;
    for (double e : expect_seq) is_level |= std::fabs(v - e) < kTol;
    ASSERT_TRUE(is_level) << "row " << k << ": u " << v << " is no mapped level";
    if (seen.empty() || std::fabs(seen.back() - v) > kTol) {
      seen.push_back(v);
      first_row.push_back(k);
    }
  }
  ASSERT_EQ(seen.size(), expect_seq.size());
  for (size_t i = 0; i < seen.size(); ++i) EXPECT_NEAR(seen[i], expect_seq[i], kTol) << i;
  // 2. Tick alignment: a level never shows in a row the host had already
  //    published when the axis was set (rows hold the stick applied over
  //    [t_k, t_k+1), read at tick k).
  for (size_t i = 0; i < levels.size(); ++i) EXPECT_GT(first_row[i + 1], k_at_set[i]) << "level " << i;
  // And the state message of every row carries that row's u.
  for (size_t k = 0; k < sm.size(); ++k) ASSERT_NEAR(sm[k].u, u[k], kTol) << k;

  // 3. Unplugged: the invalid bit, the stale bit, and u fades from the held
  //    -4 deg to exactly 0 without ever growing; then stays 0 until the replug.
  int64_t k_valid_again = -1;
  for (int64_t k = kReplugAt; k < kRunTicks; ++k)
    if (std::fabs(u[static_cast<size_t>(k)] - after_replug.u) < kTol) {
      k_valid_again = k;
      break;
    }
  ASSERT_GT(k_valid_again, 0) << "the replugged stick never reached the run";
  EXPECT_GT(k_valid_again, k_at_set.back());
  bool saw_stale = false, saw_zero = false;
  for (int64_t k = k_invalid; k < k_valid_again; ++k) {
    const size_t i = static_cast<size_t>(k);
    saw_stale |= (sm[i].status & st::kStickStale) != 0;
    if (k > k_invalid) EXPECT_LE(std::fabs(u[i]), std::fabs(u[i - 1]) + kTol) << "fade grew at row " << k;
    if (saw_zero) EXPECT_EQ(u[i], 0.0) << k;
    saw_zero |= u[i] == 0.0;
    EXPECT_TRUE(std::fabs(u[i]) <= 4.0 + kTol && u[i] <= kTol) << k;  // between the held -4 and 0
  }
  int64_t k_zero = -1;
  for (int64_t k = k_invalid; k < k_valid_again && k_zero < 0; ++k)
    if (u[static_cast<size_t>(k)] == 0.0) k_zero = k;
  std::string lags;
  for (size_t i = 0; i < levels.size(); ++i) lags += " " + std::to_string(first_row[i + 1] - k_at_set[i]);
  std::printf(
      "rows: level lag after the set (ticks):%s; invalid from row %lld, u = 0 from row %lld, "
      "replugged value from row %lld (set after row %lld)\n",
      lags.c_str(), static_cast<long long>(k_invalid), static_cast<long long>(k_zero),
      static_cast<long long>(k_valid_again), static_cast<long long>(k_at_set.back()));
  EXPECT_TRUE(saw_stale);
  EXPECT_TRUE(saw_zero) << "the fade never reached 0 in " << (k_valid_again - k_invalid) << " rows";
  // No invalid bit before the unplug.
  for (int64_t k = 0; k < kUnplugAt; ++k) EXPECT_FALSE(sm[static_cast<size_t>(k)].status & st::kStickInvalid) << k;

  // 4. Replugged: the new value holds to the end, not stale any more; the
  //    invalid bit clears once the last invalid sample is older than the stale timeout.
  for (int64_t k = k_valid_again; k < kRunTicks; ++k) {
    EXPECT_NEAR(u[static_cast<size_t>(k)], after_replug.u, kTol) << k;
    EXPECT_FALSE(sm[static_cast<size_t>(k)].status & st::kStickStale) << k;
  }
  EXPECT_FALSE(sm.back().status & st::kStickInvalid);

  SDL_JoystickClose(j);
  while (SDL_NumJoysticks() > 0 && SDL_JoystickIsVirtual(0)) SDL_JoystickDetachVirtual(0);
  SDL_Quit();
}

}  // namespace
}  // namespace cybercue::stick
