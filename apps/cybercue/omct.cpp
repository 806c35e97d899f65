// cybercue omct: an OMCT-style frequency-response test of the complete cueing
// chain (washout -> limiter -> IK -> actuator model -> FK -> the pilot's
// specific force and rates), cueing/omct.h.
//   cybercue omct --platform P --washout W [--tests FILE] [--no-actuator] --out DIR
// W is a washout chain file (config/washout/*.yaml) or a motion condition
// name (no-motion, k0.5-w0.5, k1-w0.5, one-to-one, k<K>-w<omega>) for the
// seed's Eq. (1) chain. Writes DIR/omct.csv, DIR/omct.json and, unless
// --no-plots, DIR/figures/omct-<test>.png (scripts/plot_omct.py). Bad input:
// one line, exit 1, nothing written.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <vector>
#include <string>

#include "command.h"
#include "cybercue/io/json.h"
#include "cybercue/config/chain_file.h"
#include "cybercue/config/platform_file.h"
#include "cybercue/cueing/omct.h"
#include "cybercue/cueing/perception.h"
#include "cybercue/error.h"
#include "cybercue/config/task_config.h"
#include "cybercue/io/number.h"
#include "cybercue/io/text.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/washout/chain.h"

namespace cybercue::app {
namespace {

namespace fs = std::filesystem;

struct OmctOptions {
  std::string platform, washout, tests, out, perception;
  bool no_actuator = false, no_plots = false;
};

using io::JsonString;

washout::ChainSpec ResolveWashout(const std::string& w, std::string* label) {
  if (fs::exists(w)) {
    *label = w;
    return config::LoadChainSpec(w);
  }
  for (const auto& c : washout::SeedConditions())
    if (c.name == w) {
      *label = "Eq. (1) " + c.name;
      return washout::Eq1ChainSpec(c);
    }
  washout::Condition c;
  if (washout::ParseConditionName(w, &c)) {
    *label = "Eq. (1) " + c.name;
    return washout::Eq1ChainSpec(c);
  }
  throw InputError(
      "--washout: '" + w +
      "' is neither a file nor a condition name (no-motion, k0.5-w0.5, k1-w0.5, one-to-one, k<K>-w<omega>)");
}

int RunOmctCommand(const OmctOptions& o) {
  // Everything is loaded and checked before anything is written.
  const std::string pfile = o.platform.empty() ? config::DefaultPlatformFile() : o.platform;
  const auto pcfg = config::LoadPlatformConfig(pfile);
  std::string wlabel;
  const auto chain = ResolveWashout(o.washout, &wlabel);
  const std::string tfile = o.tests.empty() ? cueing::DefaultOmctFile() : o.tests;
  const auto def = cueing::LoadOmctDefinition(tfile);
  const bool actuator = !o.no_actuator;
  // --perception: per point the perceived error (perception.h) and whether a
  // pilot would notice it at the test's amplitude; without it the outputs
  // are exactly what they were.
  std::optional<cueing::PerceptionModel> perc;
  if (!o.perception.empty()) perc = cueing::LoadPerceptionFile(o.perception);

  const auto t0 = std::chrono::steady_clock::now();
  const auto points = cueing::RunOmct(def, chain, pcfg, actuator);
  const bool linear = cueing::HasLinearResponse(chain);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> perr(points.size(), 0.0);
  std::vector<bool> noticed(points.size(), false);
  int noticeable = 0;
  if (perc)
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      double amp = 0.0;
      for (const auto& t : def.tests)
        if (t.name == p.test) amp = t.amplitude;
      const int in = static_cast<int>(p.input);
      perr[i] = cueing::PerceivedError(*perc, in, p.output, p.response, p.omega);
      noticed[i] = amp * perr[i] > cueing::AxisThreshold(*perc, p.output);
      if (noticed[i]) ++noticeable;
    }

  fs::create_directories(o.out);
  const fs::path dir(o.out);
  {
    std::ofstream csv(dir / "omct.csv");
    csv << "test,input,output,omega,gain,phase_deg,limited" << (perc ? ",perceived_error,noticeable" : "") << "\n";
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      csv << p.test << ',' << cueing::ChannelName(p.input) << ',' << cueing::SimOutputName(p.output) << ','
          << io::FormatNumber(p.omega, io::General(10)) << ',' << io::FormatNumber(p.gain, io::General(10)) << ','
          << io::FormatNumber(p.phase_deg, io::General(10)) << ',' << (p.limited ? 1 : 0);
      if (perc) csv << ',' << io::FormatNumber(perr[i], io::General(10)) << ',' << (noticed[i] ? 1 : 0);
      csv << '\n';
    }
    if (!csv) throw InputError((dir / "omct.csv").string() + ": cannot write");
  }
  {
    std::ofstream js(dir / "omct.json");
    js << "{\n  \"platform\": " << JsonString(pfile) << ",\n  \"washout\": " << JsonString(wlabel)
       << ",\n  \"tests_file\": " << JsonString(tfile) << ",\n  \"actuator\": " << (actuator ? "true" : "false")
       << ",\n  \"linear_description\": " << (linear ? "true" : "false");
    if (actuator)
      js << ",\n  \"actuator_model\": {\"bandwidth_hz\": "
         << io::FormatNumber(pcfg.motion_model.bandwidth_hz, io::General(10))
         << ", \"damping\": " << io::FormatNumber(pcfg.motion_model.damping, io::General(10))
         << ", \"delay_s\": " << io::FormatNumber(pcfg.motion_model.delay_s, io::General(10)) << "}";
    js << ",\n  \"cabin_point_m\": [" << io::FormatNumber(chain.cabin_point[0], io::General(10)) << ", "
       << io::FormatNumber(chain.cabin_point[1], io::General(10)) << ", "
       << io::FormatNumber(chain.cabin_point[2], io::General(10))
       << "],\n  \"seconds\": " << io::FormatNumber(secs, io::General(10)) << ",\n  \"points\": [";
    for (size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      js << (i ? ",\n" : "\n") << "    {\"test\": " << JsonString(p.test) << ", \"input\": \""
         << cueing::ChannelName(p.input) << "\", \"output\": \"" << cueing::SimOutputName(p.output)
         << "\", \"main\": " << (p.main ? "true" : "false")
         << ", \"omega\": " << io::FormatNumber(p.omega, io::General(10))
         << ", \"gain\": " << io::FormatNumber(p.gain, io::General(10))
         << ", \"phase_deg\": " << io::FormatNumber(p.phase_deg, io::General(10))
         << ", \"limited\": " << (p.limited ? "true" : "false")
         << ", \"amplitude\": " << io::FormatNumber(p.amplitude, io::General(10))
         << ", \"analytic_gain\": " << (linear ? io::FormatNumber(std::abs(p.analytic), io::General(10)) : "null")
         << ", \"analytic_phase_deg\": "
         << (linear ? io::FormatNumber(std::arg(p.analytic) * 180.0 / M_PI, io::General(10)) : "null");
      if (perc)
        js << ", \"perceived_error\": " << io::FormatNumber(perr[i], io::General(10))
           << ", \"noticeable\": " << (noticed[i] ? "true" : "false");
      js << "}";
    }
    js << "\n  ]";
    if (perc) js << ",\n  \"perception\": " << JsonString(o.perception);
    js << "\n}\n";
    if (!js) throw InputError((dir / "omct.json").string() + ": cannot write");
  }
  int limited = 0, mains = 0;
  for (const auto& p : points)
    if (p.main) {
      ++mains;
      if (p.limited) ++limited;
    }
  std::printf("omct: %zu tests x %zu frequencies (%s, %s, actuator model %s) in %.2f s\n", def.tests.size(),
              def.frequencies.size(), pfile.c_str(), wlabel.c_str(), actuator ? "on" : "off", secs);
  std::printf("omct: %d of %d test points limited (marked in omct.csv)\n", limited, mains);
  if (!linear)
    std::printf(
        "omct: %s is a planner (type: mpc) with no linear description: every point is a describing function at "
        "its test's amplitude (omct.json's amplitude); analytic_gain and analytic_phase_deg are null\n",
        wlabel.c_str());
  if (perc)
    std::printf("omct: %d of %zu points noticeable at the test amplitudes (%s)\n", noticeable, points.size(),
                perc->name.c_str());
  std::printf("omct: wrote %s and %s\n", (dir / "omct.csv").c_str(), (dir / "omct.json").c_str());
  if (!o.no_plots) {
    const char* py = std::getenv("CYBERCUE_PYTHON");
    const std::string python = py && *py ? py : (fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3");
    const std::string script =
        (fs::path(CYBERCUE_SOURCE_CONFIG_DIR).parent_path() / "scripts" / "plot_omct.py").string();
    const std::string cmd = io::ShellQuote(python) + " " + io::ShellQuote(script) + " " + io::ShellQuote(o.out);
    std::fflush(stdout);
    if (std::system(cmd.c_str()) != 0)
      std::fprintf(stderr, "omct: warning: plotting failed (%s); the CSV and JSON are complete\n", cmd.c_str());
  }
  return 0;
}

Registrar omct_command{
    "omct",
    "OMCT-style frequency response of the complete cueing chain (washout, limiter, actuator model, "
    "pilot's specific force and rates)",
    [](CLI::App& sub) -> Action {
      auto o = std::make_shared<OmctOptions>();
      sub.add_option("--platform", o->platform, "Platform file (default: config/platform/simona.yaml)");
      sub.add_option("--washout", o->washout,
                     "Washout chain file (config/washout/*.yaml) or a condition name for Eq. (1)")
          ->required();
      sub.add_option("--tests", o->tests, "Test definitions (default: config/omct/icao-9625.yaml)");
      sub.add_flag("--no-actuator", o->no_actuator,
                   "Drive the platform by its setpoints (no actuator model); by default the platform "
                   "file's motion_model parameters are used even if it is not enabled there");
      sub.add_flag("--no-plots", o->no_plots, "Do not run scripts/plot_omct.py");
      sub.add_option("--perception", o->perception,
                     "Perception models (config/perception/*.yaml): add each point's perceived error and "
                     "whether it is noticeable at the test's amplitude");
      sub.add_option("--out", o->out, "Output directory")->required();
      return [o] { return RunOmctCommand(*o); };
    }};

}  // namespace
}  // namespace cybercue::app
