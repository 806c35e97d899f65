// cybercue import: runs out of MATLAB .mat (v4, v5, v7.3) and HDF5 files, by
// a mapping file that names the variables, written as run CSVs that
// identify, frf, experiment (a plan's data folder) and every other command
// read. identify and frf also read such files directly with --mapping.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cybercue/error.h"
#include "cybercue/exchange/import.h"

namespace cybercue::app {
namespace {

namespace fs = std::filesystem;

struct ImportArgs {
  std::string mapping;
  std::string out;
  std::vector<std::string> files;
};

int RunImport(const ImportArgs& a) {
  const exchange::Mapping m = exchange::LoadMapping(a.mapping);
  // Every file is read and checked before anything is written.
  std::vector<io::RunData> runs;
  std::vector<std::string> paths;
  for (const auto& f : a.files)
    for (auto& r : exchange::ImportRuns(m, f)) {
      const fs::path p = fs::path(a.out) / (r.table.file + ".csv");
      for (const auto& q : paths)
        if (q == p.string())
          throw InputError(f + ": run '" + r.table.file +
                           "' is also in another file; set output: "
                           "in " +
                           a.mapping + " (e.g. \"{file}-{run}\")");
      paths.push_back(p.string());
      runs.push_back(std::move(r));
    }
  for (size_t i = 0; i < runs.size(); ++i) {
    fs::create_directories(fs::path(paths[i]).parent_path());
    exchange::WriteImportedRunCsv(paths[i], runs[i]);
    std::printf("%s\n", paths[i].c_str());
  }
  return 0;
}

Registrar import_command{
    "import", "Write run CSVs from MATLAB .mat (v5, v7.3) or HDF5 files, by a mapping file naming the variables",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<ImportArgs>();
      sub.add_option("--mapping", o->mapping,
                     "Mapping file (YAML): columns, units, time or sample rate, runs "
                     "(docs/data-exchange.md)")
          ->required();
      sub.add_option("--out", o->out, "Folder for the run CSVs (<output>.csv each)")->required();
      sub.add_option("files", o->files, ".mat or HDF5 files")->required();
      return [o] { return RunImport(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
