// The manifest's pieces: JSON round trip (read back by an independent parser
// too: python3's json), FNV-1a against published test vectors, the run seed
// against experiment::RunSeed, the version against `cybercue --version`, the
// default subject index.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <regex>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/experiment/plan.h"
#include "cybercue/session/manifest.h"
#include "cybercue/session/session.h"

namespace cybercue::session {
namespace {

using cybercue::testing::RunCybercue;
using cybercue::testing::TempDir;

Manifest Sample() {
  Manifest m;
  m.cybercue_version = Version();
  m.subject = "S\"1";  // quotes must survive
  m.subject_index = 3;
  m.order_source = "latin_square";
  m.order = {"k1-w0.5", "no-motion"};
  m.mode = "pilot";
  m.seed = 18446744073709551615ull;  // the largest seed survives exactly
  m.inputs = {{"protocol", "/x/p.yaml", "fnv1a64:0123456789abcdef"}};
  RunRecord r;
  r.condition = "k1-w0.5";
  r.kind = kMeasurement;
  r.index = 2;
  r.score = 0.1 + 0.2;  // not exactly representable in short decimal
  r.start_utc = "2026-12-16T06:00:00.000Z";
  r.end_utc = "2026-12-16T06:01:30.000Z";
  r.seed = 12345678901234567890ull;
  r.files = {"k1-w0.5/rep2.csv", "k1-w0.5/rep2.lcm"};
  m.runs = {r};
  AbortRecord a;
  a.run = r;
  a.run.score = std::nan("");
  a.run.seed.reset();
  a.run.end_utc = "";
  a.reason = "interrupted";
  a.detail = "line\nbreak";
  a.ticks = 4711;
  m.aborted = {a};
  m.in_progress = r;
  StickProvenance sp;
  sp.source = "device";
  sp.publisher_id = static_cast<int64_t>(0xfedcba9876543210ull);  // negative as int64: survives as hex
  sp.session_nonce = 1;
  sp.publisher = "cybercue cockpit 0.1.0";
  sp.device_name = "Stick \"X\"";
  sp.device_guid = "03000000c82d00000090000011010000";
  sp.profile_file = "/lab/stick.yaml";
  sp.profile_hash = "fnv1a64:00000000000000ff";
  sp.profile_matches_protocol = false;
  sp.samples = 18000;
  sp.other_publishers = 1;
  m.runs[0].stick = sp;
  m.aborted[0].run.synthetic_stick = true;
  m.blind = true;
  m.allow_synthetic_stick = true;
  m.training = {{"k1-w0.5", 8, false, 7.25, true}, {"no-motion", 5, true, std::nan(""), false}};
  m.created_utc = m.updated_utc = UtcNow();
  return m;
}

TEST(Manifest, RoundTrip) {
  TempDir t;
  const Manifest m = Sample();
  WriteManifest(t / "session.json", m);
  const Manifest b = ReadManifest(t / "session.json");
  EXPECT_EQ(ManifestJson(b), ManifestJson(m));
  EXPECT_EQ(b.seed, m.seed);
  ASSERT_EQ(b.runs.size(), 1u);
  EXPECT_EQ(b.runs[0].score, 0.1 + 0.2);  // shortest round-trip decimals: bit exact
  EXPECT_EQ(*b.runs[0].seed, 12345678901234567890ull);
  EXPECT_TRUE(std::isnan(b.aborted[0].run.score));
  EXPECT_FALSE(b.aborted[0].run.seed.has_value());
  EXPECT_EQ(b.aborted[0].detail, "line\nbreak");
  EXPECT_EQ(b.subject, "S\"1");
  ASSERT_TRUE(b.in_progress.has_value());
  ASSERT_TRUE(b.runs[0].stick);
  EXPECT_EQ(b.runs[0].stick->publisher_id, static_cast<int64_t>(0xfedcba9876543210ull));
  EXPECT_EQ(b.runs[0].stick->device_name, "Stick \"X\"");
  EXPECT_EQ(b.runs[0].stick->profile_matches_protocol, std::optional<bool>(false));
  EXPECT_FALSE(b.runs[0].synthetic_stick);
  EXPECT_TRUE(b.aborted[0].run.synthetic_stick);
  EXPECT_FALSE(b.aborted[0].run.stick);
  EXPECT_TRUE(b.blind);
  EXPECT_TRUE(b.allow_synthetic_stick);
  ASSERT_EQ(b.training.size(), 2u);
  EXPECT_TRUE(b.training[0].max_runs_without_asymptote);
  EXPECT_EQ(b.training[0].spread_pct, 7.25);
  EXPECT_TRUE(std::isnan(b.training[1].spread_pct));
}

// A manifest written before the score was named score_rms_e_run, and
// before stick provenance, blind and training ends were recorded, still reads;
// a new one carries both score keys with the same value.
TEST(Manifest, EarlierManifestsReadAndTheScoreHasItsPlainName) {
  TempDir t;
  std::string old = ManifestJson(Sample());
  old = std::regex_replace(old, std::regex(", \"score_rms_e_run\": [^,]+"), "");
  old = std::regex_replace(old, std::regex(",\n *\"synthetic_stick\": [a-z]+, \"stick\": (null|\\{[^}]*\\})"), "");
  old = std::regex_replace(old, std::regex("  \"blind\"[\\s\\S]*?(  \"in_progress\")"), "$1");
  ASSERT_EQ(old.find("score_rms_e_run"), std::string::npos);
  ASSERT_EQ(old.find("synthetic_stick"), std::string::npos);
  cybercue::testing::WriteFile(t / "old.json", old);
  const Manifest b = ReadManifest(t / "old.json");
  ASSERT_EQ(b.runs.size(), 1u);
  EXPECT_EQ(b.runs[0].score, 0.1 + 0.2);  // from "score"
  EXPECT_FALSE(b.runs[0].stick);
  EXPECT_FALSE(b.blind);
  EXPECT_TRUE(b.training.empty());
  // Written now: "score" and "score_rms_e_run", equal, read back by python's json.
  WriteManifest(t / "new.json", Sample());
  const std::string cmd = "python3 -c \"import json; m=json.load(open('" + (t / "new.json") +
                          "')); r=m['runs'][0]; assert r['score']==r['score_rms_e_run']==0.1+0.2; "
                          "assert m['aborted'][0]['score_rms_e_run'] is None; "
                          "assert m['training'][0]['max_runs_without_asymptote'] is True; "
                          "assert r['stick']['publisher_id']=='fedcba9876543210'\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(Manifest, IsJsonForAnIndependentParser) {
  TempDir t;
  WriteManifest(t / "session.json", Sample());
  const auto r = RunCybercue("--version");  // keeps the binary built; unused here
  const std::string cmd = "python3 -c \"import json,sys; m=json.load(open('" + (t / "session.json") +
                          "')); assert m['runs'][0]['seed']==12345678901234567890; "
                          "assert m['aborted'][0]['score'] is None; assert m['order']==['k1-w0.5','no-motion']\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(Manifest, UnreadableIsOneLine) {
  TempDir t;
  cybercue::testing::WriteFile(t / "session.json", "{\"format\": 2}");
  try {
    ReadManifest(t / "session.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("session.json"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

TEST(Manifest, Fnv1aTestVectors) {
  // Published FNV-1a 64-bit vectors (Fowler/Noll/Vo reference test suite).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ull);
  TempDir t;
  cybercue::testing::WriteFile(t / "f", "foobar");
  EXPECT_EQ(HashFile(t / "f"), "fnv1a64:85944171f73967e8");
  EXPECT_THROW(HashFile(t / "missing"), InputError);
}

TEST(Manifest, RunSeedIsTheExperimentsDerivation) {
  for (int i = 1; i <= 3; ++i)
    for (const char* kind : {kTraining, kMeasurement})
      EXPECT_EQ(SessionRunSeed(7, "S1", "k1-w0.5", kind, i),
                experiment::RunSeed(7, "S1", std::string("k1-w0.5/") + kind, i));
  EXPECT_NE(SessionRunSeed(1, "S1", "c", kTraining, 1), SessionRunSeed(1, "S1", "c", kMeasurement, 1));
}

TEST(Manifest, VersionIsTheCliVersion) {
  const auto r = RunCybercue("--version");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, "cybercue " + Version() + "\n");
}

TEST(Manifest, UtcIsIso8601WithMilliseconds) {
  const std::string s = UtcNow();
  ASSERT_EQ(s.size(), 24u) << s;
  EXPECT_EQ(s[4], '-');
  EXPECT_EQ(s[10], 'T');
  EXPECT_EQ(s[19], '.');
  EXPECT_EQ(s.back(), 'Z');
}

TEST(SubjectIndex, NextFreeIndexAndOwnRecordedIndex) {
  TempDir t;
  const std::string d = t.path().string();
  EXPECT_EQ(DefaultSubjectIndex(d + "/none", "A"), 0);  // no folder yet
  auto put = [&](const std::string& subject, int index) {
    std::filesystem::create_directories(t / subject);
    Manifest m = Sample();
    m.subject = subject;
    m.subject_index = index;
    WriteManifest(t / (subject + "/session.json"), m);
  };
  put("B", 0);
  EXPECT_EQ(DefaultSubjectIndex(d, "A"), 1);  // a new subject gets the next index
  put("C", 1);
  EXPECT_EQ(DefaultSubjectIndex(d, "A"), 2);
  EXPECT_EQ(DefaultSubjectIndex(d, "C"), 1);  // an existing subject keeps its own
  std::filesystem::remove_all(t / "B");
  EXPECT_EQ(DefaultSubjectIndex(d, "A"), 0);     // a freed index is reused first
  std::filesystem::create_directories(t / "D");  // a folder without manifest takes none
  EXPECT_EQ(DefaultSubjectIndex(d, "A"), 0);
}

}  // namespace
}  // namespace cybercue::session
