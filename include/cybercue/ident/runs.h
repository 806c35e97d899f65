#pragma once
// The identifier's io adapter (the CLI layer and the batch runner): run files
// read by io::ReadRunCsv in, result JSON out (result_io.h). The core
// (identifier.h) depends on signal and pilot only.
#include <string>
#include <vector>

#include "cybercue/ident/identifier.h"
#include "cybercue/ident/result_io.h"
#include "cybercue/io/run_csv.h"

namespace cybercue::ident {

std::vector<RunSignals> ToRunSignals(const std::vector<io::RunData>& runs);

// PrepareData + Identify on runs read with io::ReadRunCsv. Throws InputError.
Result Identify(const std::vector<io::RunData>& runs, const Options& options = {});

// AverageRunSignals (identifier.h: the same checks and tolerances) on runs
// read with io::ReadRunCsv or transport::ReadHostLog: file, t, ft, fd of the
// first run; phi, e, phi_w, u averaged. Every run must have phi.
io::RunData AverageRuns(const std::vector<io::RunData>& runs);

}  // namespace cybercue::ident
