// The one run record (task/run_record.h) and its converters, against the rows
// they come from (a 20 s closed loop of the shipped task and pilot):
//   rows -> record: exact;
//   rows -> run CSV -> io::ReadRunCsv: each value within the rad -> deg -> rad
//     round trip of its row (the file holds degrees at round-trip precision);
//   row -> state message: degrees as x * 180 / pi computed here;
//   rows -> state messages -> LCM log -> transport::ReadHostLog: bit for bit
//     the CSV's record (both carry the same degree doubles), which is why host
//     logs and run files identify alike.
// ident::RunSignals is the record itself (checked at compile time).
#include "cybercue/task/run_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <type_traits>
#include <vector>

#include "common/cli.h"
#include "cybercue/config/pilot_file.h"
#include "cybercue/config/task_config.h"
#include "cybercue/ident/identifier.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/pilot/simulated_pilot.h"
#include "cybercue/task/run_loop.h"
#include "cybercue/transport/host_log.h"
#include "cybercue/transport/lcm_bus.h"
#include "cybercue/transport/messages.h"

namespace cybercue::task {
namespace {

namespace fs = std::filesystem;

static_assert(std::is_same_v<ident::RunSignals, RunRecord>, "the identifier reads the run record");
static_assert(std::is_base_of_v<RunRecord, io::RunData>, "a run file read back is a run record");

// rad -> deg -> rad in IEEE doubles: a few ulp of the value.
constexpr double kRoundTripRel = 4 * std::numeric_limits<double>::epsilon();
constexpr double kDeg = 180.0 / std::numbers::pi;

std::vector<RunRow> ClosedLoopRows(long long ticks) {
  const auto cfg = config::LoadTaskConfig(config::DefaultTaskFile());
  const auto cond = config::ResolveCondition(cfg, "k1-w0.5");
  RollTrackingTask task(cfg.task, cond, config::DefaultMotionSetup());
  pilot::SimulatedPilot pilot(config::LoadPilotFile(config::DefaultPilotFile(cfg, cond)), cfg.task.dt, 7, true);
  return RunOffline(task, pilot, ticks);
}

void ExpectRoundTrip(const std::vector<double>& got, const std::vector<double>& want, const char* col) {
  ASSERT_EQ(got.size(), want.size()) << col;
  for (size_t k = 0; k < want.size(); ++k)
    ASSERT_NEAR(got[k], want[k], kRoundTripRel * std::abs(want[k])) << col << " at " << k;
}

class RunRecordTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { rows_ = new std::vector<RunRow>(ClosedLoopRows(2000)); }
  static void TearDownTestSuite() { delete rows_; }
  static const std::vector<RunRow>& rows() { return *rows_; }
  static std::vector<RunRow>* rows_;
};
std::vector<RunRow>* RunRecordTest::rows_ = nullptr;

TEST_F(RunRecordTest, RowsToRecordAreTheRowsColumns) {
  const RunRecord r = ToRunRecord(rows(), "label");
  ASSERT_EQ(r.size(), rows().size());
  EXPECT_EQ(r.name, "label");
  for (size_t k = 0; k < rows().size(); ++k) {
    const RunRow& w = rows()[k];
    ASSERT_EQ(r.t[k], w.t);
    ASSERT_EQ(r.ft[k], w.ft);
    ASSERT_EQ(r.fd[k], w.fd);
    ASSERT_EQ(r.phi[k], w.phi);
    ASSERT_EQ(r.e[k], w.e);
    ASSERT_EQ(r.phi_w[k], w.phi_w);
    ASSERT_EQ(r.u[k], w.u);
  }
  // A closed loop: the pilot moved the stick and the aircraft rolled.
  double u_max = 0, phi_max = 0;
  for (size_t k = 0; k < r.size(); ++k) {
    u_max = std::max(u_max, std::abs(r.u[k]));
    phi_max = std::max(phi_max, std::abs(r.phi[k]));
  }
  EXPECT_GT(u_max, 1e-3);
  EXPECT_GT(phi_max, 1e-3);
}

TEST_F(RunRecordTest, RecordToRowsAndBackIsExact) {
  const RunRecord r = ToRunRecord(rows());
  const std::vector<RunRow> back = ToRunRows(r);
  ASSERT_EQ(back.size(), rows().size());
  for (size_t k = 0; k < back.size(); ++k) {
    ASSERT_EQ(back[k].k, rows()[k].k);
    ASSERT_EQ(back[k].legs[0], 0.0);  // a record carries no platform columns
  }
  const RunRecord again = ToRunRecord(back);
  EXPECT_EQ(again.t, r.t);
  EXPECT_EQ(again.phi, r.phi);
  EXPECT_EQ(again.phi_w, r.phi_w);
  EXPECT_EQ(again.u, r.u);
}

TEST_F(RunRecordTest, CsvRoundTripGivesTheRecord) {
  testing::TempDir tmp;
  const std::string csv = (tmp.path() / "run.csv").string();
  io::WriteRunCsv(csv, rows());
  const io::RunData d = io::ReadRunCsv(csv);
  const RunRecord want = ToRunRecord(rows());
  EXPECT_EQ(d.name, csv);
  EXPECT_EQ(d.t, want.t);  // seconds are written as they are
  ExpectRoundTrip(d.ft, want.ft, "ft");
  ExpectRoundTrip(d.fd, want.fd, "fd");
  ExpectRoundTrip(d.phi, want.phi, "phi");
  ExpectRoundTrip(d.e, want.e, "e");
  ExpectRoundTrip(d.phi_w, want.phi_w, "phi_w");
  ExpectRoundTrip(d.u, want.u, "u");
}

TEST_F(RunRecordTest, StateMessageIsTheRowInDegrees) {
  for (size_t k = 0; k < rows().size(); k += 97) {
    const RunRow& w = rows()[k];
    const transport::StateMsg m = transport::ToStateMsg(w, 1234 + static_cast<int64_t>(k), 16, 0);
    EXPECT_EQ(m.seq, w.k);
    EXPECT_EQ(m.utime, 1234 + static_cast<int64_t>(k));
    EXPECT_EQ(m.status, 16);
    EXPECT_EQ(m.t, w.t);
    const double rad[] = {w.ft, w.fd, w.phi, w.e, w.phi_w, w.u};
    const double deg[] = {m.ft, m.fd, m.phi, m.e, m.phi_w, m.u};
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(deg[i], rad[i] * kDeg, kRoundTripRel * std::abs(rad[i] * kDeg)) << k;
  }
}

TEST_F(RunRecordTest, HostLogReadsBackBitForBitAsTheCsv) {
  testing::TempDir tmp;
  const std::string csv = (tmp.path() / "run.csv").string();
  const std::string log = (tmp.path() / "run.lcm").string();
  io::WriteRunCsv(csv, rows());
  {
    transport::LcmLogWriter w(log);
    char buf[transport::kMaxEncoded];
    for (const RunRow& r : rows()) {
      const transport::StateMsg m = transport::ToStateMsg(r, 1000 * r.k, 0, 0);
      const int n = transport::Encode(m, buf, sizeof buf);
      ASSERT_GT(n, 0);
      w.Write(transport::kStateChannel, m.utime, buf, n);
    }
  }
  const io::RunData from_csv = io::ReadRunCsv(csv);
  const io::RunData from_log = transport::ReadHostLog(log);
  EXPECT_EQ(from_log.t, from_csv.t);
  EXPECT_EQ(from_log.ft, from_csv.ft);
  EXPECT_EQ(from_log.fd, from_csv.fd);
  EXPECT_EQ(from_log.phi, from_csv.phi);
  EXPECT_EQ(from_log.e, from_csv.e);
  EXPECT_EQ(from_log.phi_w, from_csv.phi_w);
  EXPECT_EQ(from_log.u, from_csv.u);
}

}  // namespace
}  // namespace cybercue::task
