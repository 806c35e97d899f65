// cybercue export: runs (run CSVs, host logs, or files imported by a mapping)
// and result JSONs (identify --out, experiment) as one MATLAB .mat (v5 or
// v7.3) or HDF5 file. Layout: exchange/export.h, docs/data-exchange.md.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/error.h"
#include "cybercue/exchange/export.h"
#include "cybercue/exchange/import.h"
#include "cybercue/io/run_csv.h"
#include "cybercue/transport/host_log.h"

namespace cybercue::app {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string out;
  std::string format;
  std::string mapping;
  std::vector<std::string> files;
};

int RunExport(const ExportArgs& a) {
  const exchange::ExportFormat format = exchange::ParseExportFormat(a.format, a.out);
  std::optional<exchange::Mapping> mapping;
  if (!a.mapping.empty()) mapping = exchange::LoadMapping(a.mapping);
  auto kind = [&](const std::string& f) {
    const std::string ext = fs::path(f).extension().string();
    if (ext == ".json" || ext == ".csv" || ext == ".lcm") return ext;
    if (!mapping)
      throw InputError(f + ": not a run CSV, host log (.lcm) or result (.json); give --mapping for .mat/HDF5 data");
    return std::string("mapped");
  };
  // Run files are named by their paths below their common folder; imported
  // runs by the mapping's output.
  std::vector<std::string> run_files, results;
  for (const auto& f : a.files) {
    const std::string k = kind(f);
    if (k == ".csv" || k == ".lcm") run_files.push_back(f);
    if (k == ".json") results.push_back(f);
  }
  const std::vector<std::string> file_names = exchange::ExportNames(run_files);
  std::vector<io::RunData> runs;
  std::vector<std::string> names;
  size_t next = 0;
  for (const auto& f : a.files) {
    const std::string k = kind(f);
    if (k == ".csv" || k == ".lcm") {
      runs.push_back(k == ".csv" ? io::ReadRunCsv(f) : transport::ReadHostLog(f));
      names.push_back(file_names[next++]);
    } else if (k == "mapped") {
      for (auto& r : exchange::ImportRuns(*mapping, f)) {
        names.push_back(r.table.file);
        runs.push_back(std::move(r));
      }
    }
  }
  exchange::WriteExport(a.out, format, runs, names, results);
  return 0;
}

Registrar export_command{
    "export", "Write runs and identification results as a MATLAB .mat (v5, v7.3) or HDF5 file",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<ExportArgs>();
      sub.add_option("--out", o->out, "Output file (.mat: v5; .h5/.hdf5: HDF5)")->required();
      sub.add_option("--format", o->format, "mat (v5), mat73 or hdf5 (default: by --out's extension)");
      sub.add_option("--mapping", o->mapping, "Mapping file for .mat/HDF5 runs among the inputs");
      sub.add_option("files", o->files, "Run CSVs, host logs (.lcm), result JSONs, mapped data files")->required();
      return [o] { return RunExport(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
