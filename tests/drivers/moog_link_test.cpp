// The driver and its 60 Hz link against `cybercue platform-emulator`, a
// separate process, over loopback inside a private network namespace: a full
// engage-run-park with every command the emulator logged checked against the
// envelope and velocity limits; a fault injected mid-run; feedback silenced
// mid-run; and the bad-input errors of the emulator.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/wait.h>

#include <cmath>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/drivers/moog_driver.h"
#include "cybercue/drivers/rig_output.h"
#include "cybercue/error.h"
#include "host/host_test_util.h"

extern char** environ;

namespace cybercue::drivers {
namespace {

using moog::Command;
constexpr double kDt = 0.01;
constexpr double kTolF32 = 1e-6;   // f32 on the wire (|values| < 1)
constexpr double kTolStep = 1e-6;  // f32 rounding of two consecutive values
constexpr uint16_t kPort = 10991;

platform::PoseLimits MoogLimits() {
  return config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml").limits;
}

pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(CYBERCUE_BIN));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, CYBERCUE_BIN, nullptr, nullptr, argv.data(), environ) != 0) return -1;
  return pid;
}

int StopAndWait(pid_t pid) {
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

struct LogRow {
  double t;
  uint32_t word;
  double dof[6];
  std::string state;
};

std::vector<LogRow> ReadLog(const std::string& file) {
  std::vector<LogRow> rows;
  std::istringstream in(testing::Slurp(file));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    if (c.size() < 11 || c[1].empty()) continue;
    LogRow r;
    r.t = std::stod(c[0]);
    r.word = static_cast<uint32_t>(std::stoul(c[1]));
    for (int i = 0; i < 6; ++i) r.dof[i] = std::stod(c[3 + i]);
    r.state = c[9];
    rows.push_back(r);
  }
  return rows;
}

// A 100 Hz loop of driver and link for up to `seconds`, the setpoint a large
// slow sine from `run_from` on, a park request at `park_at` (if >= 0).
struct Session {
  DriverFault fault = DriverFault::kNone;
  DriverState final_state = DriverState::kIdle;
  double engaged_at = -1, fault_at = -1;
  LinkCounts counts;
};

Session RunDriver(double seconds, double park_at, double feedback_timeout_s = 0.5) {
  DriverParams dp;
  dp.limits = MoogLimits();
  dp.feedback_timeout_s = feedback_timeout_s;
  MoogDriver d(dp);
  LinkParams lp;
  lp.port = kPort;
  lp.limits = dp.limits;
  MoogLink link(lp);
  link.Start();
  Session s;
  timespec next;
  clock_gettime(CLOCK_MONOTONIC, &next);
  const int64_t t0 = MonotonicNs();
  bool park_sent = false;
  for (int k = 0; k < static_cast<int>(seconds / kDt); ++k) {
    next.tv_nsec += 10'000'000;
    if (next.tv_nsec >= 1'000'000'000) {
      next.tv_nsec -= 1'000'000'000;
      ++next.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    const int64_t now = MonotonicNs();
    const double t = static_cast<double>(now - t0) * 1e-9;
    FeedbackRecord fb;
    const bool got = link.PopNewest(fb);
    Request r = k == 0 ? Request::kEngage : Request::kNone;
    if (park_at >= 0 && t >= park_at && !park_sent && d.state() == DriverState::kEngaged) {
      r = Request::kPark;
      park_sent = true;
    }
    washout::Pose sp;
    for (int i = 0; i < 6; ++i) sp[i] = d.state() == DriverState::kEngaged ? 1.5 * std::sin(1.5 * t + i) : 0.0;
    link.Push(d.Step(now, r, sp, got ? &fb : nullptr));
    if (d.state() == DriverState::kEngaged && s.engaged_at < 0) s.engaged_at = t;
    if (d.fault() != DriverFault::kNone && s.fault_at < 0) s.fault_at = t;
    if (d.state() == DriverState::kParked) break;
  }
  // A few more PARK packets go out before the link stops.
  clock_gettime(CLOCK_MONOTONIC, &next);
  next.tv_nsec += 100'000'000;
  if (next.tv_nsec >= 1'000'000'000) {
    next.tv_nsec -= 1'000'000'000;
    ++next.tv_sec;
  }
  clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
  link.Stop();
  s.fault = d.fault();
  s.final_state = d.state();
  s.counts = link.counts();
  return s;
}

class MoogLinkTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(testing::EnterPrivateNetns()); }
  testing::TempDir dir;
};

TEST_F(MoogLinkTest, EngageRunParkAgainstTheEmulatorKeepsEveryCommandInside) {
  const std::string log = dir / "commands.csv";
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--log", log});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);  // the emulator binds its port
  const Session s = RunDriver(15.0, 3.5);
  EXPECT_EQ(StopAndWait(emu), 0);
  EXPECT_EQ(s.fault, DriverFault::kNone) << DriverFaultName(s.fault);
  EXPECT_EQ(s.final_state, DriverState::kParked);
  EXPECT_GT(s.engaged_at, 0.4);
  EXPECT_GT(s.counts.clamped, 0) << "the sine never hit a limit: the checks below would see nothing";

  const auto rows = ReadLog(log);
  ASSERT_GT(rows.size(), 100u);
  const auto lim = MoogLimits();
  EXPECT_EQ(rows.front().word, static_cast<uint32_t>(Command::kDofMode));
  bool engaged_cmd = false;
  const LogRow* prev = nullptr;
  int new_positions = 0;
  for (const auto& r : rows) {
    EXPECT_NE(r.word, static_cast<uint32_t>(Command::kDisable));
    EXPECT_NE(r.word, static_cast<uint32_t>(Command::kReset));
    EXPECT_EQ(r.state.find("FAULT"), std::string::npos) << "the emulator faulted at t = " << r.t;
    if (r.word == static_cast<uint32_t>(Command::kEngage)) engaged_cmd = true;
    if (r.word != static_cast<uint32_t>(Command::kNewPosition)) {
      prev = nullptr;
      continue;
    }
    ASSERT_TRUE(engaged_cmd) << "NEW_POSITION before ENGAGE";
    ++new_positions;
    // Wire DOF order roll pitch heave surge yaw lateral -> pose index.
    const moog::Dof d{r.dof[0], r.dof[1], r.dof[2], r.dof[3], r.dof[4], r.dof[5]};
    const washout::Pose q = moog::PoseFromDof(d, moog::Heave::kE16);
    for (int a = 0; a < 6; ++a) {
      EXPECT_GE(q[a], lim.lo[a] - kTolF32);
      EXPECT_LE(q[a], lim.hi[a] + kTolF32);
    }
    if (prev) {
      const washout::Pose p = moog::PoseFromDof(
          {prev->dof[0], prev->dof[1], prev->dof[2], prev->dof[3], prev->dof[4], prev->dof[5]}, moog::Heave::kE16);
      for (int a = 0; a < 6; ++a) EXPECT_LE(std::abs(q[a] - p[a]), lim.vmax[a] / 60.0 + kTolStep) << a;
    }
    prev = &r;
  }
  EXPECT_GT(new_positions, 100);
  EXPECT_EQ(rows.back().word, static_cast<uint32_t>(Command::kPark));
}

TEST_F(MoogLinkTest, AFaultInjectedMidRunFaultsAndSendsPark) {
  const std::string log = dir / "commands.csv";
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--fault-at", "1.0", "--log", log});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const Session s = RunDriver(4.0, -1.0);
  EXPECT_EQ(StopAndWait(emu), 0);
  EXPECT_EQ(s.fault, DriverFault::kPlatformFault);
  EXPECT_EQ(s.final_state, DriverState::kFault);
  EXPECT_NEAR(s.fault_at - s.engaged_at, 1.0, 0.3);
  const auto rows = ReadLog(log);
  ASSERT_FALSE(rows.empty());
  size_t first_fault = rows.size();
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].state == "FAULT_2" && first_fault == rows.size()) first_fault = i;
  ASSERT_LT(first_fault, rows.size());
  EXPECT_EQ(rows.back().word, static_cast<uint32_t>(Command::kPark));
  for (size_t i = first_fault; i < rows.size(); ++i) EXPECT_NE(rows[i].word, static_cast<uint32_t>(Command::kReset));
}

TEST_F(MoogLinkTest, FeedbackSilencedMidRunIsPlatformFeedbackLost) {
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--silence-at", "1.0"});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const Session s = RunDriver(4.0, -1.0, 0.3);
  EXPECT_EQ(StopAndWait(emu), 0);
  EXPECT_EQ(s.fault, DriverFault::kFeedbackLost);
  EXPECT_NEAR(s.fault_at - s.engaged_at, 1.3, 0.3);
}

TEST_F(MoogLinkTest, APortThatCannotBindIsAOneLineError) {
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort)});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const std::string log = dir / "second.csv";
  const auto r =
      testing::RunCybercue("platform-emulator --kind moog6dof2000e --port " + std::to_string(kPort) + " --log " + log);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("cannot bind UDP port"), std::string::npos) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_FALSE(std::filesystem::exists(log)) << "partial output left behind";
  // The driver's link bound to the same port fails the same way.
  LinkParams lp;
  lp.bind_port = kPort;
  lp.limits = MoogLimits();
  try {
    MoogLink link(lp);
    ADD_FAILURE() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind UDP port 10991"), std::string::npos) << e.what();
  }
  EXPECT_EQ(StopAndWait(emu), 0);
}

// udp://ADDR:PORT?format=FILE: one datagram per frame, the template's bytes.
TEST_F(MoogLinkTest, UdpRigOutputSendsOneTemplateFramePerDatagram) {
  const int rx = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(rx, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(10993);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(rx, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const auto plat = config::LoadPlatformConfig(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml");
  RigOutput out(ParsePlatformUrl("udp://127.0.0.1:10993?format=rigs/esp32-rotary-stewart.yaml"), plat, 0.01);
  RigSample s;
  s.pose[0] = 0.05;  // x at the top of its range: FF FF; the rest at mid: 00 80
  out.Start();
  std::vector<std::vector<uint8_t>> got;
  const int64_t t_end = MonotonicNs() + 200'000'000;
  while (MonotonicNs() < t_end) {
    s.t_ns = MonotonicNs();
    out.Push(s);
    pollfd p{rx, POLLIN, 0};
    if (::poll(&p, 1, 5) > 0) {
      uint8_t buf[256];
      const ssize_t n = ::recv(rx, buf, sizeof buf, 0);
      if (n > 0) got.emplace_back(buf, buf + n);
    }
  }
  out.Stop();
  ::close(rx);
  const std::vector<uint8_t> expect = {0xAA, 0x55, 0xFF, 0xFF, 0x00, 0x80, 0x00, 0x80,
                                       0x00, 0x80, 0x00, 0x80, 0x00, 0x80, 0x80};
  ASSERT_GT(got.size(), 50u);
  for (const auto& g : got) EXPECT_EQ(g, expect);
}

TEST_F(MoogLinkTest, EmulatorBadInputIsOneLine) {
  for (const std::string& args : std::vector<std::string>{
           "--kind stewart --port 10992",
           "--kind moog6dof2000e --port 10992 --platform " + std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml",
           "--kind moog6dof2000e --port 10992 --heave e12"}) {
    const auto r = testing::RunCybercue("platform-emulator " + args);
    EXPECT_EQ(r.exit_code, 1) << args;
    EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  }
}

}  // namespace
}  // namespace cybercue::drivers
