// `cybercue import`, `identify/frf --mapping` and `cybercue export` on files
// written by scipy and h5py (make_mat_files.py) from run CSVs of `cybercue
// simulate`: imported runs are the CSVs' runs (identify's JSON and frf's CSV
// are those of the CSVs, byte for byte); exported files read back with
// scipy.io.loadmat and h5py (check_export.py) hold the CSVs' columns and the
// result's values exactly, and import back (through libmatio and libhdf5) to
// the same runs; bad input is one line naming file and key, no output.
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/io/run_csv.h"

namespace cybercue {
namespace {

using testing::RunCybercue;
using testing::TempDir;
namespace fs = std::filesystem;

std::string Script(const std::string& name) {
  return "/usr/bin/python3 " + std::string(CYBERCUE_CONFIG_DIR) + "/../tests/exchange/" + name;
}

// The identify JSON without its wall time.
std::string MaskSeconds(const std::string& json) {
  return std::regex_replace(json, std::regex("\"evaluations\": [0-9]+, \"seconds\": [0-9.e+-]+"), "");
}

bool SameRuns(const std::string& a, const std::string& b) {
  const auto x = io::ReadRunCsv(a), y = io::ReadRunCsv(b);
  return x.t == y.t && x.ft == y.ft && x.fd == y.fd && x.phi == y.phi && x.e == y.e && x.phi_w == y.phi_w && x.u == y.u;
}

class ExchangeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    std::string cmd = Script("make_mat_files.py") + " " + dir_->path().string();
    for (int k = 1; k <= 3; ++k) {
      ASSERT_EQ(RunCybercue("simulate --condition k1-w0.5 --seed " + std::to_string(k) + " --out " + Csv(k)).exit_code,
                0);
      cmd += " " + Csv(k);
    }
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    testing::WriteFile(F("v5.yaml"),
                       "columns: {t: t, ft: ft, fd: fd, phi: phi, e: e, phi_w: phi_w, u: u}\n"
                       "runs_along: columns\noutput: \"s1/k1-w0.5/run{run}\"\n");
    ASSERT_EQ(RunCybercue("identify " + Csv(1) + " --out " + F("r.json")).exit_code, 0);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string F(const std::string& n) { return *dir_ / n; }
  static std::string Csv(int k) { return *dir_ / ("run" + std::to_string(k) + ".csv"); }
  static std::string Csvs() { return Csv(1) + " " + Csv(2) + " " + Csv(3); }
  static TempDir* dir_;
};
TempDir* ExchangeCli::dir_ = nullptr;

// import writes the runs as run CSVs, in the layout a plan's data folder has
// (DIR/<subject>/<condition>/*.csv), that read back as the original runs.
TEST_F(ExchangeCli, ImportWritesTheCsvRuns) {
  TempDir out;
  const auto r = RunCybercue("import --mapping " + F("v5.yaml") + " " + F("v5.mat") + " --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), 3) << r.out;
  for (int k = 1; k <= 3; ++k) {
    const std::string f = out / ("s1/k1-w0.5/run" + std::to_string(k) + ".csv");
    ASSERT_TRUE(fs::exists(f)) << f;
    EXPECT_TRUE(SameRuns(f, Csv(k))) << k;
  }
}

// experiment reads the imported layout as a plan's recorded data: the same
// summary as the original CSVs in that layout.
TEST_F(ExchangeCli, ExperimentOnImportedRunsEqualsTheCsvs) {
  TempDir d;
  const auto r = RunCybercue("import --mapping " + F("v5.yaml") + " " + F("v5.mat") + " --out " + d / "imported");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  fs::create_directories(d / "original/s1/k1-w0.5");
  for (int k = 1; k <= 3; ++k) fs::copy_file(Csv(k), d / ("original/s1/k1-w0.5/run" + std::to_string(k) + ".csv"));
  for (const std::string which : {"imported", "original"}) {
    testing::WriteFile(d / (which + ".yaml"), "conditions: [k1-w0.5]\ndata: " + which + "\n");
    const auto e = RunCybercue("experiment --plan " + d / (which + ".yaml") + " --out " + d / ("out-" + which) +
                               " --no-figures --jobs 1 --progress 0");
    ASSERT_EQ(e.exit_code, 0) << e.out;
  }
  const std::string a = testing::ReadFile(d / "out-imported/summary.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, testing::ReadFile(d / "out-original/summary.csv"));
}

TEST_F(ExchangeCli, IdentifyAndFrfByMappingEqualTheCsvs) {
  TempDir d;
  const auto a = RunCybercue("identify --mapping " + F("v5.yaml") + " " + F("v5.mat") + " --out " + d / "a.json");
  const auto b = RunCybercue("identify " + Csvs() + " --out " + d / "b.json");
  ASSERT_EQ(a.exit_code, 0) << a.out;
  ASSERT_EQ(b.exit_code, 0) << b.out;
  EXPECT_EQ(MaskSeconds(testing::ReadFile(d / "a.json")), MaskSeconds(testing::ReadFile(d / "b.json")));
  const auto fa = RunCybercue("frf --mapping " + F("v5.yaml") + " " + F("v5.mat") + " --out " + d / "a.csv");
  const auto fb = RunCybercue("frf " + Csvs() + " --out " + d / "b.csv");
  ASSERT_EQ(fa.exit_code, 0) << fa.out;
  ASSERT_EQ(fb.exit_code, 0) << fb.out;
  EXPECT_EQ(testing::ReadFile(d / "a.csv"), testing::ReadFile(d / "b.csv"));
}

TEST_F(ExchangeCli, BadImportIsOneLineAndWritesNothing) {
  TempDir d;
  testing::WriteFile(d / "bad.yaml", "columns: {t: t, u: nope}\nruns_along: columns\n");
  const std::string out = d / "out";
  // The good file first: nothing is written when a later one fails.
  const auto r = RunCybercue("import --mapping " + d / "bad.yaml" + " " + F("v5.mat") + " --out " + out);
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
  EXPECT_NE(r.out.find("v5.mat"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("columns.u"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  testing::WriteFile(d / "typo.yaml", "columns: {t: t, u: u}\nrun_along: columns\n");
  const auto t = RunCybercue("identify --mapping " + d / "typo.yaml" + " " + F("v5.mat"));
  EXPECT_EQ(t.exit_code, 1) << t.out;
  EXPECT_EQ(testing::CountLines(t.out), 1) << t.out;
  EXPECT_NE(t.out.find("typo.yaml:2"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("run_along"), std::string::npos) << t.out;
}

// Each format, read back by scipy/h5py and by cybercue's own import.
class ExportFormats : public ExchangeCli, public ::testing::WithParamInterface<const char*> {};

TEST_P(ExportFormats, ReadBackExactly) {
  const std::string fmt = GetParam();
  TempDir d;
  const std::string out = d / (fmt == "hdf5" ? "x.h5" : "x.mat");
  const auto r = RunCybercue("export --format " + fmt + " --out " + out + " " + Csvs() + " " + F("r.json"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string check = Script("check_export.py") + " " + fmt + " " + out + " " + F("r.json") + " " + Csvs();
  EXPECT_EQ(std::system(check.c_str()), 0) << check;
  const std::string map = d / "back.yaml";
  const std::string var = fmt == "hdf5" ? "runs/run{run}/" : "runs({run}).";
  std::string yaml = "columns:\n";
  for (const char* c : {"t", "ft", "fd", "phi", "e", "phi_w", "u", "x", "roll", "l1", "limited"})
    yaml += std::string("  ") + c + ": \"" + var + c + "\"\n";
  yaml += "runs: [1, 2, 3]\noutput: \"back{run}\"\n";
  testing::WriteFile(map, yaml);
  const auto back = RunCybercue("import --mapping " + map + " " + out + " --out " + d.path().string());
  ASSERT_EQ(back.exit_code, 0) << back.out;
  for (int k = 1; k <= 3; ++k) EXPECT_TRUE(SameRuns(d / ("back" + std::to_string(k) + ".csv"), Csv(k))) << k;
}

INSTANTIATE_TEST_SUITE_P(Format, ExportFormats, ::testing::Values("mat5", "mat73", "hdf5"));

// Lab data straight to HDF5 (export --mapping): runs named by the mapping's
// output, nested as groups, and the same runs when read back.
TEST_F(ExchangeCli, ExportOfMappedDataKeepsTheirNames) {
  TempDir d;
  const auto r = RunCybercue("export --mapping " + F("v5.yaml") + " " + F("v5.mat") + " --out " + d / "lab.h5");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::string yaml = "columns:\n";
  for (const char* c : {"t", "ft", "fd", "phi", "e", "phi_w", "u"})
    yaml += std::string("  ") + c + ": runs/s1/k1-w0.5/run{run}/" + c + "\n";
  testing::WriteFile(d / "back.yaml", yaml + "runs: [1, 2, 3]\noutput: \"b{run}\"\n");
  const auto back =
      RunCybercue("import --mapping " + d / "back.yaml" + " " + d / "lab.h5" + " --out " + d.path().string());
  ASSERT_EQ(back.exit_code, 0) << back.out;
  for (int k = 1; k <= 3; ++k) EXPECT_TRUE(SameRuns(d / ("b" + std::to_string(k) + ".csv"), Csv(k))) << k;
}

TEST_F(ExchangeCli, BadExportIsOneLineAndWritesNothing) {
  TempDir d;
  for (const std::string args :
       {"export --out " + d / "x.mat " + d / "missing.csv", "export --out " + d / "x.txt " + Csv(1),
        "export --format matlab --out " + d / "x.mat " + Csv(1), "export --out " + d / "x.mat " + F("v5.mat")}) {
    const auto r = RunCybercue(args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.out;
    EXPECT_EQ(testing::CountLines(r.out), 1) << r.out;
    EXPECT_FALSE(fs::exists(d / "x.mat")) << args;
  }
}

}  // namespace
}  // namespace cybercue
