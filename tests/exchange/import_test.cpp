// Importing runs from MATLAB .mat (v5, v7.3) and HDF5 files by a mapping
// file (exchange/import.h): files written by scipy.io.savemat and h5py from
// run CSVs (tests/exchange/make_mat_files.py, run here with Debian's
// python3-scipy and python3-h5py) import to the same runs, bit for bit, as
// io::ReadRunCsv makes of those CSVs; bad mappings and data give one line
// naming the file and the key.
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli.h"
#include "cybercue/error.h"
#include "cybercue/exchange/import.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/units.h"
#include "ident/ident_test_support.h"

namespace cybercue::exchange {
namespace {

using cybercue::testing::TempDir;
constexpr int kRuns = 3;
constexpr double kRateTimeTol = 1e-12;  // s: k/100 vs the CSV's k*0.01

// Bitwise equality (NaN-safe, -0 distinct from 0).
::testing::AssertionResult SameBits(const std::vector<double>& a, const std::vector<double>& b,
                                    const std::string& what) {
  if (a.size() != b.size())
    return ::testing::AssertionFailure() << what << ": " << a.size() << " vs " << b.size() << " samples";
  if (!a.empty() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) != 0)
    return ::testing::AssertionFailure() << what << ": values differ";
  return ::testing::AssertionSuccess();
}

class ImportFiles : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto cfg = ident::test::Config();
    for (int k = 1; k <= kRuns; ++k) {
      const auto r = ident::test::SimulateRun(cfg, "k1-w0.5", ident::test::TruePilot("k1-w0.5"), 0.01, 1,
                                              static_cast<uint64_t>(k), true);
      ident::test::WriteRun(Csv(k), r);
    }
    std::string cmd =
        "/usr/bin/python3 " + std::string(CYBERCUE_CONFIG_DIR) + "/../tests/exchange/make_mat_files.py " + Dir();
    for (int k = 1; k <= kRuns; ++k) cmd += " " + Csv(k);
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string Dir() { return dir_->path().string(); }
  static std::string F(const std::string& n) { return *dir_ / n; }
  static std::string Csv(int k) { return *dir_ / ("run" + std::to_string(k) + ".csv"); }
  static Mapping Map(const std::string& yaml) { return ParseMapping(yaml, "map.yaml"); }
  static void ExpectSameAsCsv(const std::vector<io::RunData>& got) {
    ASSERT_EQ(got.size(), static_cast<size_t>(kRuns));
    for (int k = 1; k <= kRuns; ++k) {
      const io::RunData want = io::ReadRunCsv(Csv(k));
      const io::RunData& g = got[static_cast<size_t>(k - 1)];
      EXPECT_TRUE(SameBits(g.t, want.t, "t")) << k;
      EXPECT_TRUE(SameBits(g.ft, want.ft, "ft")) << k;
      EXPECT_TRUE(SameBits(g.fd, want.fd, "fd")) << k;
      EXPECT_TRUE(SameBits(g.phi, want.phi, "phi")) << k;
      EXPECT_TRUE(SameBits(g.e, want.e, "e")) << k;
      EXPECT_TRUE(SameBits(g.phi_w, want.phi_w, "phi_w")) << k;
      EXPECT_TRUE(SameBits(g.u, want.u, "u")) << k;
      for (const char* c : {"t", "ft", "fd", "phi", "e", "phi_w", "u"})
        EXPECT_TRUE(SameBits(g.table.Column(c), want.table.Column(c), std::string("table ") + c)) << k;
    }
  }
  static std::string Error(const std::string& yaml, const std::string& file) {
    try {
      ImportRuns(Map(yaml), F(file));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  static TempDir* dir_;
};
TempDir* ImportFiles::dir_ = nullptr;

const char* kMatrixMap = R"(
columns: {t: t, ft: ft, fd: fd, phi: phi, e: e, phi_w: phi_w, u: u}
runs_along: columns
output: "run{run}"
)";

TEST_F(ImportFiles, ScipyV5MatricesAreTheCsvRuns) {
  const auto runs = ImportRuns(Map(kMatrixMap), F("v5.mat"));
  ExpectSameAsCsv(runs);
  EXPECT_EQ(runs[1].table.file, "run2");
  EXPECT_EQ(runs[1].name, F("v5.mat") + "[2]");
}

TEST_F(ImportFiles, ScipyCompressedV7IsTheCsvRuns) { ExpectSameAsCsv(ImportRuns(Map(kMatrixMap), F("v7.mat"))); }

// A file cut short is refused, never read with the missing bytes as zeros.
TEST_F(ImportFiles, TruncatedFilesAreRefused) {
  for (const std::string name : {"v5.mat", "v7.mat", "plain.h5"}) {
    const std::string bytes = cybercue::testing::ReadFile(F(name));
    const std::string cut = F("cut-" + name);
    cybercue::testing::WriteFile(cut, bytes.substr(0, bytes.size() * 99 / 100));
    std::string m;
    try {
      ImportRuns(Map(name == "plain.h5" ? "columns: {t: runs/run1/t, u: runs/run1/u}\n" : kMatrixMap), cut);
    } catch (const InputError& e) {
      m = e.what();
    }
    EXPECT_EQ(m.rfind(cut + ": ", 0), 0u) << name << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    // MAT v5/v7: by the elements' extents (libmatio alone reads a cut
    // variable with zeros for the missing bytes).
    if (name != "plain.h5") EXPECT_NE(m.find("truncated"), std::string::npos) << m;
  }
}

// A v5 matrix whose dimensions claim far more numbers than the file holds
// (found by mutating bytes: libmatio accepts it, and reading 3e9 numbers
// hung): refused as malformed. The first variable's columns are the int32
// at byte 164 (header 128, matrix tag 8, array flags 16, dimensions tag 8,
// rows 4).
TEST_F(ImportFiles, DimensionsBeyondTheDataAreRefused) {
  std::string bytes = cybercue::testing::ReadFile(F("v5.mat"));
  int32_t cols = 0;
  std::memcpy(&cols, bytes.data() + 164, 4);
  ASSERT_EQ(cols, kRuns);  // the layout this test assumes (first variable: samples x runs)
  cols = 1006632962;
  std::memcpy(bytes.data() + 164, &cols, 4);
  const std::string bad = F("huge-dims.mat");
  cybercue::testing::WriteFile(bad, bytes);
  std::string m;
  try {
    ImportRuns(Map(kMatrixMap), bad);
  } catch (const InputError& e) {
    m = e.what();
  }
  EXPECT_EQ(m.rfind(bad + ": columns.", 0), 0u) << m;
  EXPECT_NE(m.find("malformed"), std::string::npos) << m;
}

TEST_F(ImportFiles, ScipyV5StructArrayIsTheCsvRuns) {
  ExpectSameAsCsv(ImportRuns(Map(R"(
columns:
  t: "runs({run}).t"
  ft: "runs({run}).ft"
  fd: "runs({run}).fd"
  phi: "runs({run}).phi"
  e: "runs({run}).e"
  phi_w: "runs({run}).phi_w"
  u: "runs({run}).u"
runs: [1, 2, 3]
)"),
                             F("struct5.mat")));
}

TEST_F(ImportFiles, H5pyV73MatIsTheCsvRuns) {
  ExpectSameAsCsv(ImportRuns(Map(R"(
columns: {t: "t_{run}", ft: "ft_{run}", fd: "fd_{run}", phi: "phi_{run}", e: "e_{run}", phi_w: "phi_w_{run}", u: "u_{run}"}
runs: [1, 2, 3]
)"),
                             F("v73.mat")));
}

TEST_F(ImportFiles, H5pyPlainHdf5IsTheCsvRuns) {
  ExpectSameAsCsv(ImportRuns(Map(R"(
columns:
  t: runs/run{run}/t
  ft: runs/run{run}/ft
  fd: runs/run{run}/fd
  phi: runs/run{run}/phi
  e: runs/run{run}/e
  phi_w: runs/run{run}/phi_w
  u: runs/run{run}/u
runs: [1, 2, 3]
)"),
                             F("plain.h5")));
}

TEST_F(ImportFiles, SampleRateRadiansAndConstants) {
  const auto runs = ImportRuns(Map(R"(
columns: {ft: ft, e: e, u: {variable: u, units: rad}, phi_w: 0}
sample_rate_hz: 100
t0_s: 0
runs_along: columns
)"),
                               F("v5.mat"));
  ASSERT_EQ(runs.size(), static_cast<size_t>(kRuns));
  const io::RunData want = io::ReadRunCsv(Csv(2));
  const auto& g = runs[1];
  ASSERT_EQ(g.t.size(), want.t.size());
  for (size_t k = 0; k < g.t.size(); ++k) EXPECT_NEAR(g.t[k], want.t[k], kRateTimeTol);
  EXPECT_TRUE(SameBits(g.e, want.e, "e"));
  // units: rad: the file's numbers are taken as rad (here the CSV's degree
  // numbers), and the table holds them in degrees.
  EXPECT_TRUE(SameBits(g.u, want.table.Column("u"), "u"));
  for (size_t k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(g.table.Column("u")[k], want.table.Column("u")[k] * kRadToDeg);
  EXPECT_EQ(g.phi_w, std::vector<double>(g.t.size(), 0.0));
  EXPECT_TRUE(g.fd.empty());
}

TEST_F(ImportFiles, ReadRunsWithoutMappingReadsCsvs) {
  const auto runs = ReadRuns({Csv(1), Csv(2), Csv(3)});
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_TRUE(SameBits(runs[2].u, io::ReadRunCsv(Csv(3)).u, "u"));
}

// Bad data: one line naming the data file, the mapping key and the variable.
TEST_F(ImportFiles, BadDataNamesFileAndKey) {
  struct Case {
    std::string yaml, file, key, words;
  };
  const std::vector<Case> cases = {
      {"columns: {t: t, u: nope}\nruns_along: columns\n", "v5.mat", "columns.u", "not found"},
      {"columns: {t: runs/run1/t, u: short}\n", "plain.h5", "columns.u", "samples"},
      {"columns: {t: runs/run1/t, u: runs/run1/missing}\n", "plain.h5", "columns.u", "not found"},
      {"columns: {t: t, u: label}\n", "v5.mat", "columns.u", "not a numeric"},
      {"columns: {t: t, u: u}\n", "v5.mat", "columns.u", "runs_along"},
      {"columns: {t: \"runs({run}).t\", u: \"runs({run}).u\"}\nruns: [1, 4]\n", "struct5.mat", "columns.t", "beyond"},
      {"columns: {t: t_1, u: \"u_1(2)\"}\n", "v73.mat", "columns.u", "not a struct or cell"},
  };
  for (const auto& c : cases) {
    const std::string m = Error(c.yaml, c.file);
    EXPECT_NE(m.find(F(c.file)), std::string::npos) << c.yaml << " -> " << m;
    EXPECT_NE(m.find(c.key), std::string::npos) << c.yaml << " -> " << m;
    EXPECT_NE(m.find(c.words), std::string::npos) << c.yaml << " -> " << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  const std::string none = Error("columns: {t: t, u: u}\nruns_along: columns\n", "run1.csv");
  EXPECT_NE(none.find("run1.csv"), std::string::npos) << none;
}

// Bad mappings: one line "map.yaml:<line>: key '<key>': ...".
TEST(ImportMapping, BadMappingNamesLineAndKey) {
  struct Case {
    std::string yaml, key, words;
  };
  const std::vector<Case> cases = {
      {"columns: {t: t, u: u}\nunits: degree\n", "units", "unknown unit"},
      {"columns: {t: t, u: {variable: u, units: grad}}\n", "units", "unknown unit"},
      {"columns: {t: t, u: u}\nsample_rat_hz: 100\n", "sample_rat_hz", "unknown key"},
      {"columns: {t: t, stick: u}\n", "stick", "unknown run-file column"},
      {"columns: {u: u}\n", "columns", "no time"},
      {"columns: {t: t, u: u}\nsample_rate_hz: 100\n", "sample_rate_hz", "not both"},
      {"columns: {t: t, u: \"u{run}\"}\n", "columns", "no runs"},
      {"columns: {t: t, u: u}\nruns: [1, 1]\n", "runs", "twice"},
      {"columns: {t: t, u: u}\nruns_along: diagonal\n", "runs_along", "expected columns"},
      {"columns: {t: t, u: \"u{run}\"}\nruns: [1, 2]\noutput: same\n", "output", "same name"},
  };
  for (const auto& c : cases) {
    std::string m;
    try {
      ParseMapping(c.yaml, "map.yaml");
    } catch (const InputError& e) {
      m = e.what();
    }
    EXPECT_EQ(m.rfind("map.yaml:", 0), 0u) << c.yaml << " -> " << m;
    EXPECT_NE(m.find(c.key), std::string::npos) << c.yaml << " -> " << m;
    EXPECT_NE(m.find(c.words), std::string::npos) << c.yaml << " -> " << m;
  }
}

}  // namespace
}  // namespace cybercue::exchange
