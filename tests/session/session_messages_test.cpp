// What the pilot station sees: session_t on CYBERCUE_SESSION, captured by
// LCM's own lcm-logger (an independent peer) over udpm:// inside a private
// network namespace. A fast-clock dry run must announce every run in order
// (countdown -> running -> score -> break, done at the end) with the run
// numbers, texts and scores of the manifest; a human session waiting for the
// operator repeats its state (10 Hz) until the operator quits with q.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "common/cli.h"
#include "host/host_test_util.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/session/latin_square.h"
#include "cybercue/session/manifest.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::session {
namespace {

namespace ph = transport::session_phase;
namespace kd = transport::session_kind;
using cybercue::testing::ReadFile;
using cybercue::testing::WriteFile;

const std::string kPilot = std::string(CYBERCUE_CONFIG_DIR) + "/pilots/motion.yaml";

struct Step {
  int32_t phase, kind, run, runs;
  std::string condition, text;
  bool operator==(const Step& o) const {
    return std::tie(phase, kind, run, runs, condition, text) ==
           std::tie(o.phase, o.kind, o.run, o.runs, o.condition, o.text);
  }
};
std::ostream& operator<<(std::ostream& os, const Step& s) {
  return os << "{phase " << s.phase << ", kind " << s.kind << ", run " << s.run << "/" << s.runs << ", " << s.condition
            << ", '" << s.text << "'}";
}

// Script text for the operator's keys: waits (up to 20 s) until the session
// in front of it prints its "press Enter" prompt, so the keys' timing counts
// from a session that is up, not from a start that can take over a second on a
// loaded machine (an Enter typed before the session had seen the stick only
// warned, and the run never started).
std::string AfterPrompt(const std::string& out) {
  return "for i in $(seq 400); do grep -q 'press Enter' " + out + " 2>/dev/null && break; sleep 0.05; done; ";
}

TEST(SessionMessages, PilotStationSeesEveryRunAndTheOperatorWait) {
  cybercue::testing::ScratchDir t("session_msgs");
  WriteFile(t / "p.yaml",
            "conditions: [no-motion, one-to-one]\n"
            "training: {min_runs: 2, max_runs: 2, asymptote: {last: 2, change_pct: 5}}\n"
            "measurement_runs: 1\nrun_length_s: 90\nbreak_s: 20\n");
  WriteFile(t / "stick.yaml", "gain: 10  # the stick profile a cockpit would use\n");
  WriteFile(t / "h.yaml", ReadFile(t / "p.yaml") + "stick_profile: stick.yaml\ncountdown_s: 0.5\n");
  WriteFile(t / "b.yaml", ReadFile(t / "p.yaml") + "blind: true\n");
  const std::string url = "'udpm://239.255.76.67:7667?ttl=0'";
  const std::string rest = " --no-platform --lcm-url " + url + " --rt-priority 0 --no-mlock";
  const std::string common = " --data " + (t / "data") + rest;
  const std::string script =
      // On LCM's default URL (= url). The fast-clock session announces its
      // first countdown once: wait until the logger has opened its file (it
      // is then running), plus a 1 s margin, also on a loaded machine (a 1 s
      // sleep without the wait for the file once missed it).
      cybercue::testing::StartLcmLogger(t / "cap.lcm", "-c CYBERCUE_SESSION", "1") + "$BIN session --protocol " +
      (t / "p.yaml") + " --subject S1 --pilot " + kPilot + " --fast-clock" + common + " </dev/null >" +
      (t / "pilot.out") + " 2>&1; echo $? >" + (t / "pilot.rc") +
      "\n"
      // The same dry run, blind (in a folder of its own: the subjects below
      // keep their Latin-square rows).
      "$BIN session --protocol " +
      (t / "b.yaml") + " --subject B1 --pilot " + kPilot + " --fast-clock --data " + (t / "blind") + rest +
      " </dev/null >" + (t / "blind.out") + " 2>&1; echo $? >" + (t / "blind.rc") +
      "\n"
      "(" +
      AfterPrompt(t / "human.out") + "sleep 1.5; echo q) | $BIN session --protocol " + (t / "h.yaml") +
      " --subject H1" + common + " >" + (t / "human.out") + " 2>&1; echo $? >" + (t / "human.rc") +
      "\n"
      // A human with a stick on the bus (cybercue stick standing in for the
      // cockpit): Enter starts at once, `a` aborts mid-run, q quits.
      "$BIN stick --sine-amp 2 --sine-freq 0.5 --duration 30 --lcm-url " +
      url +
      " >/dev/null 2>&1 &\nS=$!\n"
      // Without --allow-synthetic-stick every Enter is refused; q quits.
      "(" +
      AfterPrompt(t / "human3.out") + "sleep 1; echo; sleep 1; echo; sleep 1; echo q) | $BIN session --protocol " +
      (t / "h.yaml") + " --subject H3" + common + " >" + (t / "human3.out") + " 2>&1; echo $? >" + (t / "human3.rc") +
      "\n"
      // With it, the rehearsal flies.
      "(" +
      AfterPrompt(t / "human2.out") + "sleep 1; echo; sleep 2; echo a; sleep 0.5; echo q) | $BIN session --protocol " +
      (t / "h.yaml") + " --subject H2 --allow-synthetic-stick" + common + " >" + (t / "human2.out") +
      " 2>&1; echo $? >" + (t / "human2.rc") +
      "\n"
      "kill $S; wait $S\n"
      "sleep 0.5\nkill -INT $L\nwait $L\ntrue\n";
  ASSERT_EQ(cybercue::testing::RunInNetns(script, t / "run.sh"), 0);
  ASSERT_EQ(ReadFile(t / "pilot.rc"), "0\n") << ReadFile(t / "pilot.out");
  ASSERT_EQ(ReadFile(t / "human.rc"), "0\n") << ReadFile(t / "human.out");

  ASSERT_EQ(ReadFile(t / "blind.rc"), "0\n") << ReadFile(t / "blind.out");
  std::vector<transport::SessionMsg> pilot, human, blind, human3;
  for (const auto& e : transport::ReadLcmLog(t / "cap.lcm")) {
    if (e.channel != transport::kSessionChannel) continue;
    transport::SessionMsg m;
    ASSERT_TRUE(transport::Decode(e.data.data(), static_cast<int>(e.data.size()), m));
    if (m.subject == "S1") pilot.push_back(m);
    if (m.subject == "H1") human.push_back(m);
    if (m.subject == "B1") blind.push_back(m);
    if (m.subject == "H3") human3.push_back(m);
    EXPECT_NE(m.session_id, 0) << "subject '" << m.subject << "' phase " << m.phase;  // every message, the first too
  }
  ASSERT_FALSE(pilot.empty());
  ASSERT_FALSE(human.empty());
  ASSERT_FALSE(blind.empty());

  // One session process, one nonzero session_id on every message; another
  // process, another id (the pilot station clears an old host's fault on it).
  for (const auto* v : {&pilot, &human, &blind}) {
    EXPECT_NE(v->front().session_id, 0);
    for (const auto& x : *v) EXPECT_EQ(x.session_id, v->front().session_id);
  }
  EXPECT_NE(pilot.front().session_id, blind.front().session_id);
  EXPECT_NE(pilot.front().session_id, human.front().session_id);
  EXPECT_NE(blind.front().session_id, human.front().session_id);

  // Blind: no message to the pilot station names a condition, every one
  // says it is blind; the same runs were announced (run numbers and texts),
  // and the operator's console still names the conditions.
  const Manifest mb = ReadManifest(t / "blind/B1/session.json");
  ASSERT_TRUE(mb.complete);
  EXPECT_TRUE(mb.blind);
  int blind_running = 0;  // runs announced: entries into the running phase
  int32_t prev_phase = -1;
  for (const auto& x : blind) {
    EXPECT_EQ(x.condition, "");
    EXPECT_TRUE(x.flags & transport::session_flags::kBlind);
    for (const std::string c : {"no-motion", "one-to-one", "motion"})
      EXPECT_EQ(x.text.find(c), std::string::npos) << x.text;
    blind_running += x.phase == ph::kRunning && prev_phase != ph::kRunning;
    prev_phase = x.phase;
  }
  EXPECT_EQ(blind_running, static_cast<int>(mb.runs.size()));
  const std::string blind_out = ReadFile(t / "blind.out");
  for (const std::string c : {"no-motion", "one-to-one"}) EXPECT_NE(blind_out.find(c), std::string::npos) << blind_out;
  for (const auto& x : pilot) EXPECT_EQ(x.flags & transport::session_flags::kBlind, 0);

  // Pilot: the expected announcements, built from the manifest.
  const Manifest m = ReadManifest(t / "data/S1/session.json");
  ASSERT_TRUE(m.complete);
  std::vector<Step> want;
  std::vector<double> scores;
  for (size_t i = 0; i < m.runs.size(); ++i) {
    const auto& r = m.runs[i];
    const int32_t kind = r.kind == kTraining ? kd::kTraining : kd::kMeasurement;
    const int runs = r.kind == kTraining ? 2 : 1;
    const std::string label = r.kind + " run " + std::to_string(r.index) + " of " + std::to_string(runs);
    char sc[64];
    std::snprintf(sc, sizeof sc, "score %.3f deg", r.score);
    want.push_back({ph::kCountdown, kind, r.index, runs, r.condition, label});
    want.push_back({ph::kRunning, kind, r.index, runs, r.condition, label});
    want.push_back({ph::kScore, kind, r.index, runs, r.condition, sc});
    if (i + 1 < m.runs.size()) want.push_back({ph::kBreak, kind, r.index, runs, r.condition, "break"});
    scores.push_back(r.score);
  }
  want.push_back({ph::kDone, kd::kNone, 0, 0, m.runs.back().condition, "session complete"});
  std::vector<Step> got;
  std::vector<double> got_scores;
  for (size_t i = 0; i < pilot.size(); ++i) {
    const auto& x = pilot[i];
    if (i > 0) EXPECT_GT(x.seq, pilot[i - 1].seq);
    const Step s{x.phase, x.kind, x.run, x.runs, x.condition, x.text};
    if (got.empty() || !(got.back() == s)) {
      got.push_back(s);
      if (x.phase == ph::kScore) got_scores.push_back(x.score);
    }
  }
  EXPECT_EQ(got, want);
  EXPECT_EQ(got_scores, scores);                 // the manifest's scores, bit for bit
  EXPECT_TRUE(std::isnan(pilot.front().score));  // no score before the first run

  // Human: the second subject in DIR gets Latin-square row 1, waits for the
  // operator's Enter (the state repeated), and q ends the session, resumable.
  const Manifest h = ReadManifest(t / "data/H1/session.json");
  EXPECT_EQ(h.subject_index, 1);
  std::vector<std::string> row1;
  for (int i : WilliamsRow(2, 1)) row1.push_back(std::vector<std::string>{"no-motion", "one-to-one"}[i]);
  EXPECT_EQ(h.order, row1);
  EXPECT_TRUE(h.runs.empty());
  EXPECT_FALSE(h.complete);
  int waiting = 0;
  for (const auto& x : human)
    if (x.phase == ph::kWaiting) {
      ++waiting;
      EXPECT_EQ(x.condition, row1[0]);
      EXPECT_EQ(x.text, "training run 1 of 2");
      EXPECT_EQ(x.kind, kd::kTraining);
    }
  EXPECT_GE(waiting, 2) << "the waiting state was not repeated";
  EXPECT_EQ(human.back().phase, ph::kIdle);
  EXPECT_EQ(human.back().text, "session stopped");
  EXPECT_NE(ReadFile(t / "human.out").find("press Enter to start"), std::string::npos);

  // A human session fed by `cybercue stick` (a sine, not a cockpit's
  // device): every Enter refused, no run started, nothing recorded.
  ASSERT_EQ(ReadFile(t / "human3.rc"), "0\n") << ReadFile(t / "human3.out");
  const std::string out3 = ReadFile(t / "human3.out");
  EXPECT_NE(out3.find("refused: the stick on CYBERCUE_STICK (publisher "), std::string::npos) << out3;
  EXPECT_NE(out3.find("is not a cockpit's device: its samples are flagged synthetic (cybercue stick "),
            std::string::npos)
      << out3;
  EXPECT_NE(out3.find("--allow-synthetic-stick"), std::string::npos) << out3;
  const Manifest h3 = ReadManifest(t / "data/H3/session.json");
  EXPECT_TRUE(h3.runs.empty());
  EXPECT_TRUE(h3.aborted.empty());
  EXPECT_FALSE(h3.in_progress);
  EXPECT_FALSE(h3.allow_synthetic_stick);
  ASSERT_FALSE(human3.empty());
  for (const auto& x : human3) {
    EXPECT_NE(x.phase, ph::kCountdown);
    EXPECT_NE(x.phase, ph::kRunning);
  }

  // Human with a stick and --allow-synthetic-stick: no warning, one Enter
  // started the run, the stick reached the host (u in the aborted run's CSV
  // follows the sine), `a` aborted it; the run records the stick as synthetic.
  ASSERT_EQ(ReadFile(t / "human2.rc"), "0\n") << ReadFile(t / "human2.out");
  const std::string out2 = ReadFile(t / "human2.out");
  EXPECT_EQ(out2.find("no valid stick"), std::string::npos) << out2;
  EXPECT_NE(out2.find("rehearsal (--allow-synthetic-stick)"), std::string::npos) << out2;
  const Manifest h2 = ReadManifest(t / "data/H2/session.json");
  EXPECT_EQ(h2.subject_index, 3);
  EXPECT_TRUE(h2.allow_synthetic_stick);
  ASSERT_EQ(h2.aborted.size(), 1u) << out2;
  EXPECT_EQ(h2.aborted[0].reason, "operator abort");
  EXPECT_TRUE(h2.aborted[0].run.synthetic_stick);
  ASSERT_TRUE(h2.aborted[0].run.stick);
  const StickProvenance& sp = *h2.aborted[0].run.stick;
  EXPECT_EQ(sp.source, "synthetic");
  EXPECT_EQ(sp.publisher, "cybercue stick " + Version());
  EXPECT_EQ(sp.device_name, "sine 2 deg 0.5 Hz");
  EXPECT_EQ(sp.device_guid, "");
  EXPECT_NE(sp.publisher_id, 0);
  EXPECT_GT(sp.samples, 50);  // 100 Hz for about 2 s
  EXPECT_EQ(sp.synthetic_samples, sp.samples);
  EXPECT_EQ(sp.other_publishers, 0);
  ASSERT_FALSE(h2.aborted[0].run.files.empty());
  const io::RunData d = io::ReadRunCsv(t / ("data/H2/" + h2.aborted[0].run.files[0]));
  ASSERT_GT(d.size(), 50u);
  double umax = 0;
  for (double u : d.u) umax = std::max(umax, std::fabs(u) * 180.0 / M_PI);
  EXPECT_GT(umax, 1.0) << "the stick did not reach the run";  // the sine's 2 deg amplitude
  EXPECT_LT(umax, 2.0 + 1e-6);
}

}  // namespace
}  // namespace cybercue::session
