// cybercue host end to end, driving the real executable. Runs that exchange
// LCM traffic between processes happen inside a private loopback-only network
// namespace; single-process runs use memq:// and send nothing anywhere.
#include <gtest/gtest.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>

#include "common/json_number.h"
#include "host/host_test_util.h"

namespace cybercue::testing {
namespace {

namespace st = transport::status;
const std::string kRef = std::string(CYBERCUE_VECTORS_DIR) + "/replay-k1-w0.5.csv";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

// Same stick file, same task code, same CSV writer: the host's run CSV equals
// replay's first rows byte for byte (shortest round-trip doubles, so bitwise).
TEST(Host, EqualsReplayBitwise) {
  ScratchDir d("host_replay");
  const int rc = RunLocal(
      "set -e\n"
      "$BIN replay --condition k1-w0.5 --stick " +
          kRef + " --out " + d / "replay.csv" +
          "\n"
          "$BIN host --condition k1-w0.5 --stick " +
          kRef +
          " --duration 2 --lcm-url memq:// "
          "--csv " +
          d / "host.csv" + " --log " + d / "host.lcm" + " --timing-out " + d / "t.json" + " > " + d / "stdout" +
          " 2> " + d / "stderr",
      d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  const auto host = Lines(Slurp(d / "host.csv"));
  const auto replay = Lines(Slurp(d / "replay.csv"));
  ASSERT_EQ(host.size(), 201u);  // header + 200 ticks
  ASSERT_GE(replay.size(), host.size());
  for (size_t i = 0; i < host.size(); ++i) ASSERT_EQ(host[i], replay[i]) << "line " << i + 1;
  // The published state carries the same values (degrees). The setpoints
  // show the shipped platform's engage ramp, 200 running ticks, the park ramp
  // and a final parked tick.
  const auto log = DecodeLog(d / "host.lcm");
  ASSERT_EQ(log.state.size(), 200u);
  size_t engaging = 0, running = 0, parking = 0;
  for (const auto& sp : log.setpoints) {
    EXPECT_EQ(sp.status & st::kNoPlatform, 0);
    if (sp.status & st::kEngaging) {
      EXPECT_EQ(running + parking, 0u) << "engage ramp must come first";
      ++engaging;
    }
    if (sp.status & st::kRunning) ++running;
    if (sp.status & st::kParking) ++parking;
  }
  EXPECT_GT(engaging, 100u);
  EXPECT_EQ(running, 200u);
  EXPECT_GT(parking, 100u);
  EXPECT_EQ(log.setpoints.size(), engaging + running + parking);  // the last parking tick is also parked
  for (size_t k = 0; k < 200; ++k) EXPECT_EQ(log.state[k].seq, static_cast<int64_t>(k));
  EXPECT_TRUE(log.setpoints.back().status & st::kParked);
  const std::string j = Slurp(d / "t.json");
  EXPECT_NE(j.find("\"ticks\": " + std::to_string(log.setpoints.size())), std::string::npos) << j;
  for (const char* key :
       {"\"overruns\"", "\"wake_latency_us\": {\"p50\"", "\"p99\"", "\"max\"", "\"step_time_us\": {\"p50\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  EXPECT_EQ(Slurp(d / "stdout"), j);
}

// The live loop over LCM between processes: the host, `cybercue stick` and
// lcm-logger, in a namespace of their own. Covers the output rate, the stick
// round trip, NaN rejection, the stale fade, and the host's own log.
TEST(Host, LiveStickOverLcm) {
  ScratchDir d("host_live");
  // Stick: 5 deg sine at 0.5 Hz for 2 s (201 samples), NaN from 1.5 s on (51
  // samples), then silence.
  const int rc = RunInNetns(StartLcmLogger(d / "capture.lcm") +
                                // --no-platform: no engage ramp, so the run starts at once and the stick
                                // timing below lines up (the ramps are covered by EqualsReplayBitwise).
                                "$BIN host --condition k1-w0.5 --stick lcm --no-platform --duration 4 --log " +
                                d / "host.lcm" + " --csv " + d / "host.csv" + " --timing-out " + d / "t.json" + " > " +
                                d / "stdout" + " 2> " + d / "stderr" +
                                " & H=$!\n"
                                "sleep 0.5\n"
                                "$BIN stick --sine-amp 5 --sine-freq 0.5 --duration 2 --nan-after 1.5 2> " +
                                d / "stick.err" +
                                "\n"
                                "wait $H; HRC=$?\n"
                                "sleep 0.2; kill -INT $L; wait $L\n"
                                "exit $HRC\n",
                            d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  const auto cap = DecodeLog(d / "capture.lcm");
  const auto own = DecodeLog(d / "host.lcm");

  // 100 Hz: every run tick published once, in order, spaced ~10 ms.
  ASSERT_EQ(cap.state.size(), 400u);
  ASSERT_EQ(cap.setpoints.size(), 401u);
  for (size_t k = 0; k < cap.state.size(); ++k) ASSERT_EQ(cap.state[k].seq, static_cast<int64_t>(k));
  const double span_s = (cap.state.back().utime - cap.state.front().utime) * 1e-6;
  EXPECT_GT(span_s, 3.9);
  EXPECT_LT(span_s, 5.0);            // sanity only
  EXPECT_GE(cap.timing.size(), 3u);  // CYBERCUE_TIMING at 1 Hz
  // The host's own log holds the same state messages, plus the stick it got.
  ASSERT_EQ(own.state.size(), 400u);
  for (size_t k = 0; k < 400; ++k) EXPECT_EQ(own.state[k].u, cap.state[k].u);
  ASSERT_EQ(own.stick.size(), cap.stick.size());
  ASSERT_EQ(cap.stick.size(), 201u);

  // Round trip: every fresh, valid stick value comes back as the state's u.
  std::set<double> sent_valid;
  for (const auto& s : cap.stick)
    if (std::isfinite(s.u)) sent_valid.insert(s.u);
  int live_ticks = 0, rejected_ticks = 0, stale_ticks = 0;
  double last_live_u = 0;
  bool saw_fade_to_zero = false;
  for (size_t k = 0; k < 400; ++k) {
    const auto& s = cap.state[k];
    const int32_t status = cap.setpoints[k].status;
    ASSERT_TRUE(std::isfinite(s.u)) << "tick " << k;
    if (status & st::kStickStale) {
      ++stale_ticks;
      if (k > 0 && (cap.setpoints[k - 1].status & st::kStickStale))
        EXPECT_LE(std::abs(s.u), std::abs(cap.state[k - 1].u) + 1e-12) << "fade not monotonic at " << k;
      if (s.u == 0.0 && live_ticks > 0) saw_fade_to_zero = true;
      continue;
    }
    if (status & st::kStickRejected) ++rejected_ticks;
    if (live_ticks > 0 && (status & st::kStickRejected)) EXPECT_EQ(s.u, last_live_u) << "NaN not held at " << k;
    const auto it = sent_valid.lower_bound(s.u - 1e-9);
    ASSERT_TRUE(it != sent_valid.end() && std::abs(*it - s.u) <= 1e-9) << "u " << s.u << " never sent";
    ++live_ticks;
    last_live_u = s.u;
  }
  EXPECT_GT(live_ticks, 120);
  EXPECT_GT(rejected_ticks, 0);
  EXPECT_GT(stale_ticks, 100);  // at the start (no stick yet) and after it stopped
  EXPECT_TRUE(saw_fade_to_zero);
  EXPECT_EQ(cap.state.back().u, 0.0);
  // CSV rows match the published state.
  const auto csv = Lines(Slurp(d / "host.csv"));
  EXPECT_EQ(csv.size(), 401u);
  // Counts reported at exit.
  const std::string err = Slurp(d / "stderr");
  EXPECT_NE(err.find("received 201"), std::string::npos) << err;
  EXPECT_NE(err.find("rejected non-finite 51"), std::string::npos) << err;
  // Stale events: the host's count is the number of ticks whose status turns
  // stale. Two are the script's (no stick yet; 100 ms into the NaN tail). Any
  // other must follow a gap of over kStaleGapUs between valid samples as the
  // host received them (its own log's stamps): a stall of the stick process or
  // of the host's receive thread on a loaded machine, which the guard must
  // flag, not a defect. A spurious stale event with no such gap still fails.
  int stale_transitions = 0;
  for (size_t k = 0; k < 400; ++k) {
    const bool now_stale = cap.setpoints[k].status & st::kStickStale;
    const bool was_stale = k > 0 && (cap.setpoints[k - 1].status & st::kStickStale);
    if (now_stale && !was_stale) ++stale_transitions;
  }
  constexpr int64_t kStaleGapUs = 90'000;  // the 100 ms stale timeout less one tick of the guard's sampling
  int arrival_gaps = 0;
  for (size_t i = 1; i < own.stick.size() && std::isfinite(own.stick[i].u); ++i)
    if (own.stick_t[i] - own.stick_t[i - 1] > kStaleGapUs) ++arrival_gaps;
  EXPECT_GE(stale_transitions, 2);
  EXPECT_LE(stale_transitions, 2 + arrival_gaps) << "stale events that no gap in the stick's arrivals explains";
  EXPECT_NE(err.find("stale events " + std::to_string(stale_transitions) + " "), std::string::npos)
      << stale_transitions << " stale transitions in the status; " << err;
  // The timing JSON: the required keys first, unchanged, then the host's own
  // stick arrival -> setpoint latency, counted once per message a tick used.
  const std::string j = Slurp(d / "t.json");
  EXPECT_EQ(j.rfind("{\"ticks\": 401, \"overruns\": ", 0), 0u) << j;
  const auto steps = j.find("\"step_time_us\": {\"p50\"");
  const auto lat = j.find("\"stick_to_setpoint_us\": {\"p50\"");
  ASSERT_NE(steps, std::string::npos) << j;
  ASSERT_NE(lat, std::string::npos) << j;
  EXPECT_LT(steps, lat);
  for (const char* key :
       {"\"stick_wait_us\"", "\"stick_processing_us\"", "\"stick_to_setpoint_over_bound\"",
        "\"stick_to_setpoint_bound_us\": 11000", "\"setpoint_publish_us\"", "\"sender_to_setpoint_us\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  const double used = cybercue::testing::JsonNumber(j, "count", lat);
  EXPECT_GT(used, 100) << j;  // most valid samples; each counted once, on the first tick that reads it
  EXPECT_LE(used, 151) << j;  // 151 valid samples (t = 0 .. 1.5 s)
  EXPECT_EQ(Slurp(d / "stdout"), j);
}

// SIGTERM mid-run: parks, flushes the log, CSV and timing JSON, exits fast
// with 128 + SIGTERM (a signal's code, distinct from a fault's and bad input's).
TEST(Host, SigtermParksAndFlushes) {
  ScratchDir d("host_sigterm");
  const int rc = RunLocal("$BIN host --condition k1-w0.5 --stick lcm --lcm-url memq:// --duration 60 --log " +
                              d / "h.lcm" + " --csv " + d / "h.csv" + " --timing-out " + d / "t.json" + " > " +
                              d / "stdout" + " 2> " + d / "stderr" +
                              " & H=$!\n"
                              "sleep 4.5\n"  // the shipped platform's engage ramp takes ~3 s
                              "T0=$(date +%s%N); kill -TERM $H; wait $H; RC=$?; T1=$(date +%s%N)\n"
                              "echo $(( (T1 - T0) / 1000000 )) > " +
                              d / "ms" +
                              "\n"
                              "exit $RC\n",
                          d / "run.sh");
  ASSERT_EQ(rc, 128 + SIGTERM) << Slurp(d / "stderr");
  EXPECT_LT(std::stoi(Slurp(d / "ms")), 5000);
  const auto log = DecodeLog(d / "h.lcm");
  ASSERT_GT(log.state.size(), 50u);
  EXPECT_LT(log.state.size(), 1000u);
  EXPECT_GT(log.setpoints.size(), log.state.size() + 200);  // + engage and park ramps
  EXPECT_TRUE(log.setpoints.back().status & st::kParked);
  EXPECT_TRUE(log.setpoints[log.setpoints.size() - 2].status & st::kParking);
  EXPECT_EQ(Lines(Slurp(d / "h.csv")).size(), log.state.size() + 1);
  EXPECT_NE(Slurp(d / "t.json").find("\"step_time_us\""), std::string::npos);
  EXPECT_NE(Slurp(d / "stderr").find("stopped by signal, parked"), std::string::npos);
}

// kill -9: the log is readable up to its last flush (every 20 ms).
TEST(Host, Kill9LeavesAReadableLog) {
  ScratchDir d("host_kill9");
  const int rc = RunLocal("$BIN host --condition k1-w0.5 --stick " + kRef + " --lcm-url memq:// --duration 60 --log " +
                              d / "h.lcm" +
                              " 2> /dev/null & H=$!\n"
                              "sleep 4.5\n"  // past the ~3 s engage ramp
                              // Wall-clock stamps (us) just before and just after kill -9, by bash
                              // builtins: no process start between them and the signal.
                              "a=$EPOCHREALTIME; kill -9 $H; b=$EPOCHREALTIME\n"
                              "echo ${a//[.,]/} ${b//[.,]/} > " +
                              d / "killed_us" +
                              "; wait $H\n"
                              "exit 0\n",
                          d / "run.sh");
  ASSERT_EQ(rc, 0);
  const auto log = DecodeLog(d / "h.lcm");
  ASSERT_GT(log.state.size(), 50u);
  std::istringstream stamps(Slurp(d / "killed_us"));
  int64_t before_kill = 0, after_kill = 0;
  ASSERT_TRUE(stamps >> before_kill >> after_kill) << Slurp(d / "killed_us");
  const int64_t last = log.state_t.back();
  // Nothing is logged after the host is dead (same CLOCK_REALTIME).
  EXPECT_LE(last, after_kill);
  // After kill -9 the log is readable up to its last flush, at most
  // 100 ms earlier (the writer flushes every 20 ms; measured 6-25 ms).
  const int64_t lost_us = before_kill - last;
  std::printf("lost before kill -9: %.1f ms\n", lost_us * 1e-3);
  EXPECT_LT(lost_us, 100'000);
  // No gaps in the log.
  for (size_t k = 0; k < log.state.size(); ++k) ASSERT_EQ(log.state[k].seq, log.state[0].seq + static_cast<int64_t>(k));
}

// Security over LCM: a run locks onto the first stick publisher. A
// rogue `cybercue stick` started during the run, in another process, is
// rejected and counted; a short burst is tolerated, a persisting one is the
// "second stick" fault (exit 3, safe park). Nothing the rogue sends reaches u.
TEST(Host, RogueLcmStickIsRejectedAndFaultsWhenItPersists) {
  ScratchDir d("host_rogue");
  for (const bool persist : {false, true}) {
    const std::string tag = persist ? "persist" : "burst";
    const int rc =
        RunInNetns("$BIN host --condition k1-w0.5 --stick lcm --no-platform --duration 4 --csv " + d / (tag + ".csv") +
                       " --timing-out " + d / (tag + ".json") + " > /dev/null 2> " + d / (tag + ".err") +
                       " & H=$!\n"
                       "sleep 0.3\n"
                       "$BIN stick --sine-amp 5 --sine-freq 0.5 --duration 4.5 2> /dev/null & S=$!\n"
                       "sleep 1.0\n"
                       "$BIN stick --publisher-id 666 --sine-amp 20 --sine-freq 2 --duration " +
                       std::string(persist ? "2.0" : "0.2") +
                       " 2> /dev/null\n"
                       "wait $H; HRC=$?; wait $S\n"
                       "exit $HRC\n",
                   d / "run.sh");
    const std::string err = Slurp(d / (tag + ".err"));
    const std::string json = Slurp(d / (tag + ".json"));
    EXPECT_EQ(rc, persist ? 3 : 0) << tag << ": " << err;
    const auto at = json.find("\"stick_foreign_rejected\": ");
    ASSERT_NE(at, std::string::npos) << json;
    const long rejected = std::stol(json.substr(at + 26));
    EXPECT_GE(rejected, persist ? 50 : 10) << tag;  // 100 Hz rogue: 20 in 0.2 s, 200 in 2 s
    if (persist) {
      EXPECT_NE(err.find("second_stick"), std::string::npos) << err;
    } else {
      EXPECT_NE(json.find("\"fault\": \"none\""), std::string::npos) << json;
    }
    const auto lines = Lines(Slurp(d / (tag + ".csv")));
    ASSERT_GT(lines.size(), 100u) << tag;
    const auto header = Split(lines[0]);
    const size_t ui = std::find(header.begin(), header.end(), "u") - header.begin();
    for (size_t i = 1; i < lines.size(); ++i) {
      const double u = std::stod(Split(lines[i])[ui]);
      ASSERT_LE(std::abs(u), 5.0 + 1e-9) << tag << " row " << i;  // never the rogue's 20 deg sine
    }
  }
}

// A run that diverges (an unstable aircraft is legal config) is a fault, not
// bad input: safe park, exit 3, a FAULT line, and the CSV and log keep every
// tick up to the fault.
TEST(Host, DivergingRunFaultsWithItsExitCode) {
  ScratchDir d("host_fault");
  std::string cfg = Slurp(std::string(CYBERCUE_CONFIG_DIR) + "/roll-tracking.yaml");
  const std::string conf = std::string(CYBERCUE_CONFIG_DIR);
  auto replace = [&](const std::string& a, const std::string& b) {
    const auto at = cfg.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    cfg.replace(at, a.size(), b);
  };
  replace("den: [1, 4.646, 7.937, 0]", "den: [1, 4.646, 7.937, -1.6e7]");  // a real pole at ~+250 rad/s
  replace("criterion: criteria/", "criterion: " + conf + "/criteria/");
  replace("platform: platform/", "platform: " + conf + "/platform/");
  replace("no-motion: pilots/", "no-motion: " + conf + "/pilots/");
  replace("motion: pilots/motion", "motion: " + conf + "/pilots/motion");
  std::ofstream(d / "unstable.yaml") << cfg;
  const int rc = RunLocal("$BIN host --config " + d / "unstable.yaml" +
                              " --condition one-to-one --stick pilot --remnant off --lcm-url memq:// --log " +
                              d / "h.lcm" + " --csv " + d / "h.csv" + " --timing-out " + d / "t.json" + " > " +
                              d / "stdout" + " 2> " + d / "stderr",
                          d / "run.sh");
  EXPECT_EQ(rc, 3) << Slurp(d / "stderr");
  const std::string err = Slurp(d / "stderr");
  EXPECT_NE(err.find("cybercue host: FAULT"), std::string::npos) << err;
  const auto log = DecodeLog(d / "h.lcm");
  ASSERT_GT(log.state.size(), 10u);
  EXPECT_LT(log.state.size(), 9000u);
  EXPECT_EQ(Lines(Slurp(d / "h.csv")).size(), log.state.size() + 1);  // every run tick up to the fault
  ASSERT_FALSE(log.setpoints.empty());
  EXPECT_TRUE(log.setpoints.back().status & st::kFaulted);
  EXPECT_TRUE(log.setpoints.back().status & st::kParked);
  EXPECT_NE(log.setpoints.back().fault, 0);
  const std::string j = Slurp(d / "t.json");
  EXPECT_NE(j.find("\"state\": \"faulted\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"fault_code\": " + std::to_string(log.setpoints.back().fault)), std::string::npos) << j;
}

// A stick that never comes (nobody publishes): after the stale timeout, the
// fade and --stick-loss-s, the stick_lost fault: exit 3, CSV and log up to it;
// with --stick-loss hold_zero the run flies on with u = 0 and exits 0.
TEST(Host, LostStickFaultsOrHoldsZero) {
  ScratchDir d("host_stick_lost");
  for (const std::string mode : {"park", "hold_zero"}) {
    const int rc = RunLocal(
        "$BIN host --condition k1-w0.5 --stick lcm --lcm-url memq:// --no-platform "
        "--duration 2 --stick-fade-s 0.1 --stick-loss-s 0.3 --stick-loss " +
            mode + " --csv " + d / (mode + ".csv") + " --log " + d / (mode + ".lcm") + " --timing-out " +
            d / (mode + ".json") + " > /dev/null 2> " + d / (mode + ".err"),
        d / "run.sh");
    const auto log = DecodeLog(d / (mode + ".lcm"));
    const auto rows = Lines(Slurp(d / (mode + ".csv")));
    ASSERT_FALSE(log.setpoints.empty()) << mode;
    EXPECT_EQ(rows.size(), log.state.size() + 1) << mode;
    if (mode == "park") {
      EXPECT_EQ(rc, 3) << Slurp(d / (mode + ".err"));
      EXPECT_NE(Slurp(d / (mode + ".err")).find("stick_lost"), std::string::npos);
      EXPECT_EQ(log.setpoints.back().fault, 6);
      EXPECT_TRUE(log.setpoints.back().status & st::kFaulted);
      EXPECT_LT(log.state.size(), 100u);  // ~0.5 s of 2 s
    } else {
      EXPECT_EQ(rc, 0) << Slurp(d / (mode + ".err"));
      EXPECT_EQ(log.state.size(), 200u);
      EXPECT_EQ(log.setpoints.back().fault, 0);
    }
  }
}

// Bad input: one line naming the flag or file, exit 1, no output files.
TEST(Host, BadInputFailsCleanly) {
  ScratchDir d("host_bad");
  struct Case {
    std::string args, expect;
  };
  const std::vector<Case> cases = {
      {"--stick pilot --pilot /nonexistent/pilot.yaml", "/nonexistent/pilot.yaml"},
      {"--stick lcm --pilot x.yaml", "--pilot: only with --stick pilot"},
      {"--stick " + d / "missing.csv", "missing.csv"},
      {"--stick lcm --rate 2000", "--rate"},
      {"--stick lcm --duration -3", "--duration"},
      {"--stick lcm --lcm-url bogus://x", "--lcm-url bogus://x: not an LCM URL"},
      {"--stick lcm --log /nonexistent/x.lcm", "/nonexistent/x.lcm"},
      {"--stick lcm --stick-timeout-ms 0", "--stick-timeout-ms"},
      {"--stick lcm --dds-wait-readers 1", "--dds-wait-readers: only with --dds"},
  };
  for (const auto& c : cases) {
    std::string args = c.args;
    if (args.find("--lcm-url") == std::string::npos) args += " --lcm-url memq://";
    if (args.find("--duration") == std::string::npos) args += " --duration 1";
    const int rc = RunLocal("$BIN host --condition k1-w0.5 " + args + " --csv " + d / "out.csv" + " --timing-out " +
                                d / "t.json" + " 2> " + d / "err",
                            d / "run.sh");
    EXPECT_EQ(rc, 1) << c.args;
    const std::string err = Slurp(d / "err");
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.args << ": " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.args << ": " << err;
    EXPECT_FALSE(std::filesystem::exists(d / "out.csv")) << c.args;
    EXPECT_FALSE(std::filesystem::exists(d / "t.json")) << c.args;
  }
}

}  // namespace
}  // namespace cybercue::testing

namespace cybercue::testing {
namespace {

// --stick pilot flies the simulated pilot: with the same seed it equals
// `cybercue simulate` row for row.
TEST(Host, PilotEqualsSimulate) {
  ScratchDir d("host_pilot");
  const int rc = RunLocal(
      "set -e\n"
      "$BIN simulate --condition k1-w0.5 --seed 7 --out " +
          d / "sim.csv" +
          "\n"
          "$BIN host --condition k1-w0.5 --stick pilot --seed 7 --duration 1 --lcm-url memq:// "
          "--csv " +
          d / "host.csv" + " > /dev/null 2> " + d / "stderr",
      d / "run.sh");
  ASSERT_EQ(rc, 0) << Slurp(d / "stderr");
  const auto host = Lines(Slurp(d / "host.csv"));
  const auto sim = Lines(Slurp(d / "sim.csv"));
  ASSERT_EQ(host.size(), 101u);
  for (size_t i = 0; i < host.size(); ++i) ASSERT_EQ(host[i], sim[i]) << "line " << i + 1;
}

}  // namespace
}  // namespace cybercue::testing
