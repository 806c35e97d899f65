#include "cybercue/io/run_csv.h"

#include <cmath>
#include <numbers>

#include "cybercue/units.h"

namespace cybercue::io {
namespace {}  // namespace

void WriteRunCsv(const std::string& path, const std::vector<task::RunRow>& rows, const ExtraColumns* extra) {
  AtomicFile out(path);
  std::FILE* f = out.get();
  std::string header = "t,ft,fd,phi,e,phi_w,u,x,y,z,roll,pitch,yaw,l1,l2,l3,l4,l5,l6,limited";
  if (extra)
    for (const auto& n : extra->names) header += "," + n;
  header += "\n";
  std::fputs(header.c_str(), f);
  std::string line;
  line.reserve(512);
  char buf[40];
  auto put = [&](double v) {
    const int n = FormatDouble(buf, sizeof buf, v);
    line.append(buf, static_cast<size_t>(n));
  };
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    line.clear();
    put(r.t);
    for (double v : {r.ft, r.fd, r.phi, r.e, r.phi_w}) {
      line.push_back(',');
      put(v * kRadToDeg);
    }
    line.push_back(',');
    put(r.u * kRadToDeg);
    for (int i = 0; i < 6; ++i) {
      line.push_back(',');
      put(i < 3 ? r.pose[i] : r.pose[i] * kRadToDeg);
    }
    for (double l : r.legs) {
      line.push_back(',');
      put(l);
    }
    line.append(r.limited ? ",1" : ",0");
    if (extra)
      for (const auto& col : extra->values) {
        line.push_back(',');
        put(col[i]);
      }
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), f);
  }
  out.Commit();
}

std::vector<double> LoadStickCsv(const std::string& path, double dt, long long ticks) {
  const CsvTable t = ReadCsv(path);
  const auto& tc = t.Column("t");
  const auto& uc = t.Column("u");
  if (static_cast<long long>(t.rows()) < ticks)
    throw InputError(path + ": too short: " + std::to_string(t.rows()) + " rows, need " + std::to_string(ticks) +
                     " (one per tick)");
  const double kTimeTol = 1e-6;
  for (size_t i = 0; i < static_cast<size_t>(ticks); ++i) {
    const std::string where = path + ":" + std::to_string(t.line_of_row[i]) + ": ";
    if (i > 0 && !(tc[i] > tc[i - 1]))
      throw InputError(where + "time is not increasing (t = " + std::to_string(tc[i]) + " after " +
                       std::to_string(tc[i - 1]) + ")");
    const double expect = static_cast<double>(i) / (1.0 / dt);
    if (std::abs(tc[i] - expect) > kTimeTol) {
      if (i == 0) throw InputError(where + "time must start at 0, got " + std::to_string(tc[i]));
      throw InputError(where + "wrong sample rate: t = " + std::to_string(tc[i]) + ", expected " +
                       std::to_string(expect) + " (" + std::to_string(1.0 / dt) + " Hz, one row per tick)");
    }
  }
  std::vector<double> u(uc.begin(), uc.begin() + ticks);
  for (double& v : u) v *= kDegToRad;
  return u;
}

RunData ReadRunCsv(const std::string& path) {
  RunData d;
  d.name = path;
  d.table = ReadCsv(path);
  d.t = d.table.Column("t");
  auto deg = [&](const char* name, std::vector<double>& out) {
    if (d.table.Find(name) < 0) return;
    out = d.table.Column(name);
    for (double& v : out) v *= kDegToRad;
  };
  deg("ft", d.ft);
  deg("fd", d.fd);
  deg("phi", d.phi);
  deg("e", d.e);
  deg("phi_w", d.phi_w);
  deg("u", d.u);
  return d;
}

}  // namespace cybercue::io
