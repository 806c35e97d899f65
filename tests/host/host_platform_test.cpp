// cybercue host --platform-out against `cybercue platform-emulator`, two
// processes over loopback in a private network namespace: a full engage, run
// and park with every command the emulator logged checked against the
// platform file's envelope and velocity limits; a fault injected mid-run
// (platform_fault: PARK sent, latched, exit 3, nothing lost from the log);
// feedback silenced mid-run (platform_feedback_lost); the heave convention
// (e11 and e16 fly the same physical pose); the bad-input errors; and, in
// process, a tick with a Moog output that allocates and locks nothing.
#include "common/rt_counters.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/drivers/moog_codec.h"
#include "cybercue/drivers/moog_emulator.h"
#include "cybercue/host/host_loop.h"
#include "cybercue/host/platform_outputs.h"
#include "cybercue/host/run_setup.h"
#include "cybercue/io/csv.h"
#include "cybercue/units.h"
#include "host/host_test_util.h"

extern char** environ;

namespace cybercue::testing {
namespace {

namespace moog = drivers::moog;
namespace st = transport::status;
constexpr uint16_t kPort = 10995;
constexpr double kTolF32 = 1e-6;   // f32 on the wire (|values| < 1)
constexpr double kTolStep = 1e-6;  // f32 rounding of two consecutive values
constexpr int kFaultExit = 3;

const char* const kRunCsvHeader = "t,ft,fd,phi,e,phi_w,u,x,y,z,roll,pitch,yaw,l1,l2,l3,l4,l5,l6,limited";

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

// The emulator's --log: t_s,word,command,roll,pitch,heave,surge,yaw,lateral,state,fault.
struct EmuRow {
  double t = 0;
  uint32_t word = 0;
  double dof[6] = {};
  std::string state;
};

std::vector<EmuRow> ReadEmuLog(const std::string& file) {
  std::vector<EmuRow> rows;
  std::istringstream in(Slurp(file));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    if (c.size() < 11 || c[1].empty()) continue;
    EmuRow r;
    r.t = std::stod(c[0]);
    r.word = static_cast<uint32_t>(std::stoul(c[1]));
    for (int i = 0; i < 6; ++i) r.dof[i] = std::stod(c[3 + i]);
    r.state = c[9];
    rows.push_back(r);
  }
  return rows;
}

washout::Pose PoseOf(const EmuRow& r, moog::Heave h) {
  return moog::PoseFromDof({r.dof[0], r.dof[1], r.dof[2], r.dof[3], r.dof[4], r.dof[5]}, h);
}

uint32_t W(moog::Command c) { return static_cast<uint32_t>(c); }

std::string Url(const std::string& heave, const std::string& extra = "") {
  return "'moog6dof2000e://127.0.0.1:" + std::to_string(kPort) + "?heave=" + heave + extra + "'";
}

class HostPlatform : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(EnterPrivateNetns());
    // The shipped Moog file with its engage and park ramps at the leg speed
    // limit (about 1.2 s instead of 2.3 s each way): shorter tests.
    std::string y = Slurp(std::string(CYBERCUE_CONFIG_DIR) + "/platform/moog-6dof2000e.yaml");
    const std::string slow = "  leg_speed: 0.2 ";
    ASSERT_NE(y.find(slow), std::string::npos);
    y.replace(y.find(slow), slow.size(), "  leg_speed: 0.4 ");
    WriteFile(fast, y);
  }

  // Starts the emulator (its log in emu.csv), runs the host with `host_args`
  // (its CSV, LCM log, JSON and stderr in the scratch dir), stops the emulator.
  CommandResult Run(const std::vector<std::string>& emu_args, const std::string& host_args,
                    const std::string& tag = "") {
    std::vector<std::string> a = {"platform-emulator",   "--kind", "moog6dof2000e",        "--port",
                                  std::to_string(kPort), "--log",  dir / (tag + "emu.csv")};
    if (std::find(emu_args.begin(), emu_args.end(), "--engage-time") == emu_args.end())
      a.insert(a.end(), {"--engage-time", "0.5"});  // a fast engage keeps each run a few seconds
    a.insert(a.end(), emu_args.begin(), emu_args.end());
    const pid_t emu = Spawn(a);
    EXPECT_GT(emu, 0);
    for (int i = 0; i < 100 && !std::filesystem::exists(dir / (tag + "emu.csv")); ++i) ::usleep(10'000);
    ::usleep(100'000);  // the log is opened just before the bind
    const CommandResult r = RunCybercue("host --condition k1-w0.5 --stick pilot --seed 3 --lcm-url memq:// --csv " +
                                        dir / (tag + "run.csv") + " --log " + dir / (tag + "host.lcm") +
                                        " --timing-out " + dir / (tag + "t.json") + " " + host_args);
    EXPECT_EQ(StopAndWait(emu), 0);
    return r;
  }

  TempDir dir;
  const std::string fast = dir / "moog-fast.yaml";
};

// Collects the datagrams sent to 127.0.0.1:PORT while alive (a rig on UDP).
class UdpCapture {
 public:
  explicit UdpCapture(uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    timeval tv{0, 200'000};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    reader_ = std::thread([this] {
      uint8_t buf[256];
      while (!done_.load()) {
        const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
        if (n > 0) frames_.emplace_back(buf, buf + n);
      }
    });
  }
  ~UdpCapture() { Stop(); }
  bool ok() const { return ok_; }
  const std::vector<std::vector<uint8_t>>& Stop() {
    done_.store(true);
    if (reader_.joinable()) reader_.join();
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    return frames_;
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
  std::atomic<bool> done_{false};
  std::thread reader_;
  std::vector<std::vector<uint8_t>> frames_;
};

// Engage, run, park: the emulator saw DOF_MODE, ENGAGE, NEW_POSITION only
// after ENGAGE, each inside the envelope and within velocity_max / 60 of the
// previous, then PARK until IDLE; the host's run started only after the base
// reported ENGAGED, its CSV has the base's columns after the standard ones; a
// udp:// rig beside the base got the same setpoints.
TEST_F(HostPlatform, EngageRunParkAgainstTheEmulator) {
  // The base engages slower (3 s) than the host's ramp (2.3 s): the host
  // holds neutral until ENGAGED. A rig on udp:// beside it.
  UdpCapture rig(10998);
  ASSERT_TRUE(rig.ok());
  const auto r =
      Run({"--engage-time", "3"}, "--duration 1.5 --platform-out " + Url("e16") +
                                      " --platform-out 'udp://127.0.0.1:10998?format=rigs/esp32-rotary-stewart.yaml'");
  const auto frames = rig.Stop();
  ASSERT_EQ(r.exit_code, 0) << r.out;

  const auto rows = ReadEmuLog(dir / "emu.csv");
  ASSERT_GT(rows.size(), 100u);
  EXPECT_EQ(rows.front().word, W(moog::Command::kDofMode));
  const auto lim = MoogLimits();
  bool engage_seen = false;
  int new_positions = 0;
  const EmuRow* prev = nullptr;
  double first_engage_t = -1;
  for (const auto& e : rows) {
    EXPECT_NE(e.word, W(moog::Command::kDisable));
    EXPECT_NE(e.word, W(moog::Command::kReset));
    EXPECT_EQ(e.state.find("FAULT"), std::string::npos) << "the emulator faulted at t = " << e.t;
    if (e.word == W(moog::Command::kEngage)) {
      if (!engage_seen) first_engage_t = e.t;
      engage_seen = true;
      for (double v : e.dof) EXPECT_NEAR(v, 0.0, kTolF32) << "ENGAGE carries neutral (e16: zeros)";
    }
    if (e.word != W(moog::Command::kNewPosition)) {
      prev = nullptr;
      continue;
    }
    ASSERT_TRUE(engage_seen) << "NEW_POSITION before ENGAGE at t = " << e.t;
    ++new_positions;
    const washout::Pose q = PoseOf(e, moog::Heave::kE16);
    for (int a = 0; a < 6; ++a) {
      EXPECT_GE(q[a], lim.lo[a] - kTolF32) << a;
      EXPECT_LE(q[a], lim.hi[a] + kTolF32) << a;
    }
    if (prev) {
      const washout::Pose p = PoseOf(*prev, moog::Heave::kE16);
      for (int a = 0; a < 6; ++a) EXPECT_LE(std::abs(q[a] - p[a]), lim.vmax[a] / 60.0 + kTolStep) << a;
    }
    prev = &e;
  }
  ASSERT_GT(first_engage_t, 0.0);
  // The stream never paused from ENGAGE on (the emulator's COMM fault would
  // have fired at 0.2 s; this is the margin below it).
  for (size_t i = 1; i < rows.size(); ++i)
    if (rows[i - 1].t >= first_engage_t) EXPECT_LT(rows[i].t - rows[i - 1].t, 0.1) << "gap at t = " << rows[i].t;
  EXPECT_GT(new_positions, 60);  // 1.5 s of run at 60 Hz is 90
  EXPECT_EQ(rows.back().word, W(moog::Command::kPark));
  EXPECT_EQ(rows.back().state, "IDLE") << "the host exited before the base parked";

  // The host's log: the base's feedback, IDLE -> STANDBY -> ENGAGED ->
  // PARKING -> IDLE in order; the first run tick after the first ENGAGED.
  const auto log = DecodeLog(dir / "host.lcm");
  ASSERT_FALSE(log.platform.empty());
  const int order[] = {1, 2, 3, 7, 1};
  size_t next = 0;
  int64_t engaged_seq = -1;
  for (const auto& m : log.platform) {
    if (next < 5 && m.state == order[next]) ++next;
    if (m.state == 3 && engaged_seq < 0) engaged_seq = m.seq;
    EXPECT_EQ(m.fault_word, 0u);
    EXPECT_EQ(m.driver_fault, 0);
  }
  EXPECT_EQ(next, 5u) << "feedback states not in engage-run-park order";
  int64_t first_run_seq = -1;
  for (const auto& sp : log.setpoints)
    if ((sp.status & st::kRunning) && first_run_seq < 0) first_run_seq = sp.seq;
  ASSERT_GE(engaged_seq, 0);
  EXPECT_GT(first_run_seq, engaged_seq);
  EXPECT_EQ(log.setpoints.back().status & st::kParked, st::kParked);
  EXPECT_EQ(log.setpoints.back().fault, 0);

  // CSV: the standard columns first, then the base's.
  const std::string csv = Slurp(dir / "run.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            std::string(kRunCsvHeader) + ",base_state,base_fault,base_x,base_y,base_z,base_roll,base_pitch,base_yaw");
  const auto t = io::ReadCsv(dir / "run.csv");
  ASSERT_EQ(t.rows(), 150u);
  const auto& bs = t.Column("base_state");
  const auto& bf = t.Column("base_fault");
  for (size_t k = 0; k < t.rows(); ++k) {
    EXPECT_EQ(bs[k], 3.0) << "row " << k << ": a run row while the base was not ENGAGED";
    EXPECT_EQ(bf[k], 0.0);
  }
  // The base follows the setpoint (rate-limited, a few ticks behind): within
  // what velocity_max covers in 0.1 s.
  const char* axes[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (int a = 0; a < 6; ++a) {
    const auto& sp = t.Column(axes[a]);
    const auto& fb = t.Column(std::string("base_") + axes[a]);
    const double tol = lim.vmax[a] * 0.1 * (a < 3 ? 1.0 : kRadToDeg);
    for (size_t k = 10; k < t.rows(); ++k) EXPECT_NEAR(fb[k], sp[k], tol) << axes[a] << " row " << k;
  }
  EXPECT_NE(r.out.find("base IDLE"), std::string::npos) << r.out;
  const std::string json = Slurp(dir / "t.json");
  EXPECT_NE(json.find("\"driver_state\": \"parked\", \"driver_fault\": \"none\", \"base_state\": \"IDLE\""),
            std::string::npos)
      << json;
  EXPECT_EQ(json.find("\"park_timed_out\": true"), std::string::npos) << json;
  // The base flies the run's setpoints and neutral, never the host's own
  // engage ramp (settled -> neutral, z from +0.23 m): every NEW_POSITION's
  // heave is within the run's largest |z|.
  double zmax = 0;
  for (double z : t.Column("z")) zmax = std::max(zmax, std::abs(z));
  for (const auto& e : rows)
    if (e.word == W(moog::Command::kNewPosition))
      EXPECT_LE(std::abs(PoseOf(e, moog::Heave::kE16)[washout::kZ]), zmax + kTolF32) << "t = " << e.t;

  // The rig (ESP32 style: six u16 little-endian over +-0.05 m / +-0.35 rad,
  // XOR checksum) got the host's setpoints: the decoded roll of every frame
  // lies within the published roll setpoints' range (one count of slack; the
  // sender interpolates between ticks) and reaches its extremes within a
  // tick's step.
  EXPECT_NE(r.out.find("udp://127.0.0.1:10998"), std::string::npos) << r.out;
  ASSERT_GT(frames.size(), 500u);
  double lo = 0, hi = 0, step = 0;
  for (size_t i = 0; i < log.setpoints.size(); ++i) {
    const double roll = log.setpoints[i].pose[3] * kDegToRad;
    lo = std::min(lo, roll);
    hi = std::max(hi, roll);
    if (i) step = std::max(step, std::abs(roll - log.setpoints[i - 1].pose[3] * kDegToRad));
  }
  ASSERT_GT(hi - lo, 0.01) << "the run hardly rolled: the check below would see nothing";
  const double count = 0.7 / 65535.0;  // rad per code
  double flo = 1, fhi = -1;
  for (const auto& f : frames) {
    ASSERT_EQ(f.size(), 15u);
    uint8_t x = 0;
    for (size_t i = 2; i < 14; ++i) x ^= f[i];
    EXPECT_EQ(f[14], x) << "checksum";
    const double roll = -0.35 + (f[8] | (f[9] << 8)) * count;
    EXPECT_GE(roll, lo - count);
    EXPECT_LE(roll, hi + count);
    flo = std::min(flo, roll);
    fhi = std::max(fhi, roll);
  }
  EXPECT_GE(fhi, hi - step - count);
  EXPECT_LE(flo, lo + step + count);
}

// --fault-at: the base reports FAULT_2 (ESTOP) mid-run. The host faults with
// platform_fault, sends only PARK from then on (no RESET), latches, waits for
// the base to settle and exits 3; its log and CSV keep every tick up to the fault.
TEST_F(HostPlatform, FaultInjectedMidRunIsPlatformFault) {
  const auto r = Run({"--fault-at", "1.5"}, "--duration 5 --platform " + fast + " --platform-out " + Url("e16"));
  EXPECT_EQ(r.exit_code, kFaultExit) << r.out;
  EXPECT_NE(r.out.find("FAULT 13 (platform_fault)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stays in FAULT_2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ESTOP"), std::string::npos) << r.out;

  const auto rows = ReadEmuLog(dir / "emu.csv");
  size_t first_fault = rows.size();
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].state == "FAULT_2" && first_fault == rows.size()) first_fault = i;
  ASSERT_LT(first_fault, rows.size());
  for (size_t i = first_fault; i < rows.size(); ++i) {
    EXPECT_NE(rows[i].word, W(moog::Command::kReset));
    EXPECT_NE(rows[i].word, W(moog::Command::kDisable));
    // Commands in flight when the fault left the base; then only PARK.
    if (rows[i].t > rows[first_fault].t + 0.1) EXPECT_EQ(rows[i].word, W(moog::Command::kPark)) << rows[i].t;
  }
  EXPECT_EQ(rows.back().word, W(moog::Command::kPark));

  const std::string json = Slurp(dir / "t.json");
  EXPECT_NE(json.find("\"state\": \"faulted\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"fault_code\": 13"), std::string::npos) << json;
  EXPECT_NE(json.find("\"driver_fault\": \"platform_fault\", \"base_state\": \"FAULT_2\", \"base_fault_word\": 32768"),
            std::string::npos)
      << json;
  const auto log = DecodeLog(dir / "host.lcm");
  ASSERT_FALSE(log.setpoints.empty());
  for (size_t i = 0; i < log.setpoints.size(); ++i) ASSERT_EQ(log.setpoints[i].seq, static_cast<int64_t>(i));
  const auto& last = log.setpoints.back();
  EXPECT_EQ(last.fault, 13);
  EXPECT_EQ(last.status & st::kFaulted, st::kFaulted);
  // Every run tick before the fault is in the log and the CSV.
  const auto t = io::ReadCsv(dir / "run.csv");
  EXPECT_EQ(t.rows(), log.state.size());
  EXPECT_GT(t.rows(), 20u);
  EXPECT_LT(t.rows(), 500u);  // stopped by the fault, not the end of the run
  bool saw_fault_fb = false;
  for (const auto& m : log.platform) saw_fault_fb |= m.state == 9 && (m.fault_word & moog::kFaultEstop);
  EXPECT_TRUE(saw_fault_fb) << "the base's FAULT_2 feedback is not in the host's log";
}

// --silence-at: the base stops replying mid-run: platform_feedback_lost after
// --platform-feedback-timeout-s, PARK sent, and the host gives up waiting for
// the base after --platform-park-timeout-s (it cannot know where it is).
TEST_F(HostPlatform, FeedbackSilencedMidRunIsPlatformFeedbackLost) {
  const auto r = Run({"--silence-at", "1.5"},
                     "--duration 5 --platform " + fast +
                         " --platform-feedback-timeout-s 0.3 --platform-park-timeout-s 1 --platform-out " + Url("e16"));
  EXPECT_EQ(r.exit_code, kFaultExit) << r.out;
  EXPECT_NE(r.out.find("FAULT 14 (platform_feedback_lost)"), std::string::npos) << r.out;
  const auto rows = ReadEmuLog(dir / "emu.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().word, W(moog::Command::kPark));
  const auto log = DecodeLog(dir / "host.lcm");
  ASSERT_FALSE(log.platform.empty());
  ASSERT_FALSE(log.setpoints.empty());
  // The fault came feedback_timeout after the last packet: 0.3 s at 100 Hz
  // is 30 ticks (a tick of slack each side for the packet's arrival).
  int64_t fault_seq = -1;
  for (const auto& sp : log.setpoints)
    if (sp.fault == 14 && fault_seq < 0) fault_seq = sp.seq;
  ASSERT_GE(fault_seq, 0);
  EXPECT_NEAR(static_cast<double>(fault_seq - log.platform.back().seq), 30.0, 3.0);
}

// The operator's commands are signals to the host. SIGUSR1 (RESET) sent
// every 0.1 s from 1 s on: refused while the base is not in FAULT_2 (nothing
// sent), then, after --fault-at, one RESET takes the base from FAULT_2 back to
// IDLE; the host's own fault stays latched (exit 3).
TEST_F(HostPlatform, OperatorResetIsSentOnlyWhileTheBaseIsInFault2) {
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--fault-at", "1.5", "--log", dir / "emu.csv"});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const int rc = RunLocal("$BIN host --condition k1-w0.5 --stick pilot --duration 5 --lcm-url memq:// --platform " +
                              fast + " --platform-out " + Url("e16") + " 2> " + dir / "host.err" +
                              " > /dev/null & H=$!\n"
                              "sleep 1\n"
                              "while kill -0 $H 2>/dev/null; do kill -USR1 $H 2>/dev/null; sleep 0.1; done\n"
                              "wait $H",
                          dir / "run.sh");
  EXPECT_EQ(StopAndWait(emu), 0);
  const std::string err = Slurp(dir / "host.err");
  EXPECT_EQ(rc, kFaultExit) << err;
  EXPECT_NE(err.find("FAULT 13 (platform_fault)"), std::string::npos) << err;
  EXPECT_NE(err.find("base IDLE"), std::string::npos) << err;
  EXPECT_NE(err.find("resets sent 1"), std::string::npos) << err;
  const auto rows = ReadEmuLog(dir / "emu.csv");
  size_t first_fault = rows.size(), resets = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].state == "FAULT_2" && first_fault == rows.size()) first_fault = i;
    if (rows[i].word == W(moog::Command::kReset)) {
      ++resets;
      EXPECT_GT(i, first_fault) << "RESET before the base faulted, t = " << rows[i].t;
    }
    EXPECT_NE(rows[i].word, W(moog::Command::kDisable));
  }
  ASSERT_LT(first_fault, rows.size());
  EXPECT_GT(resets, 0u);
  EXPECT_EQ(rows.back().state, "IDLE");
}

// SIGUSR2 mid-run is the emergency DISABLE: sent at once and latched, the
// host faults with platform_fault and exits 3 without waiting for IDLE.
TEST_F(HostPlatform, OperatorEmergencyDisableIsSentAndLatched) {
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--log", dir / "emu.csv"});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const int rc =
      RunLocal("$BIN host --condition k1-w0.5 --stick pilot --duration 5 --lcm-url memq:// --platform " + fast +
                   " --platform-out " + Url("e16") + " --log " + dir / "host.lcm" + " 2> " + dir / "host.err" +
                   " > /dev/null & H=$!\n"
                   "sleep 2.5\nkill -USR2 $H\nwait $H",
               dir / "run.sh");
  EXPECT_EQ(StopAndWait(emu), 0);
  const std::string err = Slurp(dir / "host.err");
  EXPECT_EQ(rc, kFaultExit) << err;
  EXPECT_NE(err.find("FAULT 13 (platform_fault)"), std::string::npos) << err;
  EXPECT_NE(err.find("DISABLE sent: operator emergency"), std::string::npos) << err;
  const auto rows = ReadEmuLog(dir / "emu.csv");
  size_t first_disable = rows.size();
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i].word == W(moog::Command::kDisable) && first_disable == rows.size()) first_disable = i;
  ASSERT_LT(first_disable, rows.size());
  for (size_t i = first_disable; i < rows.size(); ++i) EXPECT_EQ(rows[i].word, W(moog::Command::kDisable));
  EXPECT_EQ(rows.back().state, "DISABLED");
  EXPECT_GT(DecodeLog(dir / "host.lcm").state.size(), 50u) << "the run had started";
}

// host --motion with a Moog output: the live flight model flies the base;
// the run CSV (cue's columns) gets the base's columns after its own, every
// row ENGAGED.
TEST_F(HostPlatform, LiveMotionFliesTheBaseAndKeepsItsColumns) {
  const pid_t emu = Spawn({"platform-emulator", "--kind", "moog6dof2000e", "--port", std::to_string(kPort),
                           "--engage-time", "0.5", "--log", dir / "emu.csv"});
  ASSERT_GT(emu, 0);
  ::usleep(300'000);
  const std::string sender = std::string(CYBERCUE_CONFIG_DIR) + "/../tests/host/data/send_fgnetfdm.py";
  const int rc =
      RunLocal("$BIN host --motion fgnetfdm://127.0.0.1:45123 --duration 1 --lcm-url memq:// --platform " + fast +
                   " --platform-out " + Url("e16") + " --csv " + dir / "run.csv" + " 2> " +
                   dir /
                       "host.err > /dev/null & H=$!\n"
                       "for i in $(seq 1 200); do grep -q ':B043 ' /proc/net/udp && break; sleep 0.05; done\n"
                       "python3 " +
                   sender + " 45123 8 & S=$!\nwait $H; rc=$?\nkill $S 2>/dev/null\nexit $rc",
               dir / "run.sh");
  EXPECT_EQ(StopAndWait(emu), 0);
  ASSERT_EQ(rc, 0) << Slurp(dir / "host.err");
  const auto t = io::ReadCsv(dir / "run.csv");
  ASSERT_EQ(t.rows(), 100u);
  const size_t n = t.header.size();
  ASSERT_GT(n, 8u);
  EXPECT_EQ(t.header[n - 8], "base_state");
  EXPECT_EQ(t.header[n - 1], "base_yaw");
  EXPECT_NE(std::find(t.header.begin(), t.header.end(), "f_x_sim"), t.header.end()) << "cue's columns first";
  for (double v : t.Column("base_state")) EXPECT_EQ(v, 3.0);
  for (const auto& e : ReadEmuLog(dir / "emu.csv")) EXPECT_EQ(e.state.find("FAULT"), std::string::npos) << e.t;
}

// A base slower to engage than --platform-engage-timeout-s: the run never
// starts (no run row, no NEW_POSITION), platform_engage_timeout, exit 3.
TEST_F(HostPlatform, SlowEngageIsPlatformEngageTimeout) {
  const std::vector<std::string> slow = {"--engage-time", "3"};
  // The host's ramp ends at 1.2 s; it holds neutral until the abort at 2 s.
  const auto r =
      Run(slow, "--duration 1 --platform " + fast + " --platform-engage-timeout-s 2 --platform-out " + Url("e16"));
  EXPECT_EQ(r.exit_code, kFaultExit) << r.out;
  EXPECT_NE(r.out.find("FAULT 15 (platform_engage_timeout)"), std::string::npos) << r.out;
  for (const auto& e : ReadEmuLog(dir / "emu.csv")) EXPECT_NE(e.word, W(moog::Command::kNewPosition)) << e.t;
  const auto log = DecodeLog(dir / "host.lcm");
  EXPECT_TRUE(log.state.empty());
  for (const auto& sp : log.setpoints) EXPECT_EQ(sp.status & st::kRunning, 0) << sp.seq;
}

// heave=e11 against an E11 base and heave=e16 against an E16 base: the same
// run flies the same physical pose; only the wire's heave differs, by the
// E11 offset of 0.2286 m.
TEST_F(HostPlatform, HeaveE11AndE16FlyTheSamePose) {
  const auto r16 =
      Run({"--heave", "e16"}, "--duration 0.5 --platform " + fast + " --platform-out " + Url("e16"), "e16_");
  ASSERT_EQ(r16.exit_code, 0) << r16.out;
  const auto r11 =
      Run({"--heave", "e11"}, "--duration 0.5 --platform " + fast + " --platform-out " + Url("e11"), "e11_");
  ASSERT_EQ(r11.exit_code, 0) << r11.out;
  // The host's setpoints (seeded pilot) are the same in both; the bases'
  // reported poses in cybercue's frame follow them alike.
  const auto a = io::ReadCsv(dir / "e16_run.csv");
  const auto b = io::ReadCsv(dir / "e11_run.csv");
  ASSERT_EQ(a.rows(), b.rows());
  const auto lim = MoogLimits();
  for (const char* c : {"z", "roll"}) EXPECT_EQ(a.Column(c), b.Column(c)) << c;
  const double ztol = lim.vmax[2] * 0.1;
  for (size_t k = 10; k < a.rows(); ++k) {
    EXPECT_NEAR(a.Column("base_z")[k], a.Column("z")[k], ztol) << k;
    EXPECT_NEAR(b.Column("base_z")[k], b.Column("z")[k], ztol) << k;
  }
  // On the wire: ENGAGE's heave is 0 (e16) and -0.2286 m (e11); every
  // NEW_POSITION's heave minus the convention's offset is inside the envelope.
  for (const auto& [tag, off] : {std::pair<std::string, double>{"e16_", 0.0}, {"e11_", moog::kE11NeutralHeave}}) {
    const auto rows = ReadEmuLog(dir / (tag + "emu.csv"));
    int engages = 0, positions = 0;
    for (const auto& e : rows) {
      EXPECT_EQ(e.state.find("FAULT"), std::string::npos) << tag << " t = " << e.t;
      if (e.word == W(moog::Command::kEngage)) {
        ++engages;
        EXPECT_NEAR(e.dof[2], off, kTolF32) << tag;
      }
      if (e.word == W(moog::Command::kNewPosition)) {
        ++positions;
        EXPECT_GE(e.dof[2] - off, lim.lo[2] - kTolF32) << tag;
        EXPECT_LE(e.dof[2] - off, lim.hi[2] + kTolF32) << tag;
      }
    }
    EXPECT_GT(engages, 0) << tag;
    EXPECT_GT(positions, 20) << tag;
  }
  // The host logged the raw heave beside the pose: dof heave = z + offset.
  const auto log = DecodeLog(dir / "e11_host.lcm");
  ASSERT_FALSE(log.platform.empty());
  for (const auto& m : log.platform) EXPECT_NEAR(m.dof[2], m.pose[2] + moog::kE11NeutralHeave, kTolF32);
}

// Bad input: one line, exit 1, no output file left behind.
TEST_F(HostPlatform, BadInputIsOneLine) {
  // A UDP port in use (bind=): the host's link cannot bind it.
  const int busy = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(busy, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(10996);
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  ASSERT_EQ(::bind(busy, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  struct Case {
    std::string args, expect;
  };
  const std::string simona = std::string(CYBERCUE_CONFIG_DIR) + "/platform/simona.yaml";
  const std::vector<Case> cases = {
      {"--platform-out tcp://127.0.0.1:5000", "unknown scheme 'tcp'"},
      {"--platform " + simona + " --platform-out " + Url("e16"), "envelope"},
      {"--platform-out " + Url("e16", "&bind=10996"), "cannot bind UDP port 10996"},
      {"--platform-out " + Url("e17"), "heave"},
      {"--no-platform --platform-out " + Url("e16"), "not with --no-platform"},
      {"--platform-engage-timeout-s 0 --platform-out " + Url("e16"), "--platform-engage-timeout-s"},
  };
  for (const auto& c : cases) {
    const std::string csv = dir / "bad.csv", log = dir / "bad.lcm";
    const auto r = RunCybercue("host --condition k1-w0.5 --stick pilot --duration 1 --lcm-url memq:// --csv " + csv +
                               " --log " + log + " " + c.args);
    EXPECT_EQ(r.exit_code, 1) << c.args << "\n" << r.out;
    EXPECT_EQ(CountLines(r.out), 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
    EXPECT_FALSE(std::filesystem::exists(csv)) << c.args;
    EXPECT_FALSE(std::filesystem::exists(log)) << c.args;
  }
  ::close(busy);
}

// Counts allocations and locks on the loop thread between consecutive calls
// of the fault-injection hook (inside every run and ramp tick): the platform
// output's tick (feedback pop, driver step, command push) falls in a window.
struct TickCounter {
  long long last = -1, last_locks = -1, ticks = 0, allocating = 0, locking = 0;
};
void CountTick(void* c, host::HostState, int64_t, int64_t, task::RunRow&, host::InjectedFaults&) noexcept {
  auto* x = static_cast<TickCounter*>(c);
  if (x->last >= 0 && rt_counters::t_allocs != x->last) ++x->allocating;
  if (x->last_locks >= 0 && rt_counters::t_locks != x->last_locks) ++x->locking;
  x->last = rt_counters::t_allocs;
  x->last_locks = rt_counters::t_locks;
  ++x->ticks;
}

// RunHost in process with a Moog output against the emulated base on a
// thread: engage (held until ENGAGED), 100 run ticks, park until IDLE; no
// tick allocates or locks, and every run row has its base row.
TEST_F(HostPlatform, TickWithAMoogOutputAllocatesAndLocksNothing) {
  drivers::EmulatorParams ep;
  ep.port = kPort;
  ep.limits = MoogLimits();
  ep.engage_time_s = 1.5;  // longer than the host's ramp: the hold is counted too
  std::atomic<int> stop{0};
  std::thread emu([&] { drivers::RunMoogEmulator(ep, &stop); });
  ::usleep(100'000);
  const host::RunSetup s = host::ResolveRun("", "k1-w0.5", fast, "");
  auto pilot = host::MakePilot(s, "", 1, true);
  host::PlatformOutputs outs({"moog6dof2000e://127.0.0.1:" + std::to_string(kPort) + "?heave=e16"}, s.motion.platform,
                             s.cfg.task.dt, {});
  outs.ReserveRows(100);
  host::HostParams p;
  p.run_ticks = 100;
  host::HostIo io;
  io.source = pilot.get();
  io.platform = &outs;
  TickCounter c;
  io.inject = CountTick;
  io.inject_ctx = &c;
  outs.Start();
  const host::HostResult r = host::RunHost(s, p, io);
  outs.Stop();
  stop.store(1);
  emu.join();
  ASSERT_TRUE(r.completed) << host::FaultName(r.fault);
  EXPECT_GT(c.ticks, 200);
  EXPECT_EQ(c.allocating, 0) << "of " << c.ticks << " ticks";
  EXPECT_EQ(c.locking, 0) << "of " << c.ticks << " ticks";
  const io::ExtraColumns cols = outs.Columns();
  ASSERT_EQ(cols.names.size(), 8u);
  ASSERT_EQ(cols.values[0].size(), 100u);
  for (double v : cols.values[0]) EXPECT_EQ(v, 3.0);
}

}  // namespace
}  // namespace cybercue::testing
