#pragma once
// The Python module's config objects (Config, Platform, Washout, Pilot): what
// the library's loaders read, read-only, accepted wherever a file is; their
// bindings; and the conversions to numpy and dicts the module's functions
// share. The functions themselves are bound in expose_*.cpp, cue_binding.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cybercue/config/task_config.h"
#include "cybercue/error.h"
#include "cybercue/pilot/pilot_model.h"
#include "cybercue/platform/platform_config.h"
#include "cybercue/signal/multisine.h"
#include "cybercue/washout/chain.h"

namespace cybercue::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// "" for None, else str(os.fspath(x)): paths may be str or pathlib.Path.
std::string PathArg(const py::object& o);
bool IsPathLike(const py::handle& o);

// The shipped config directory: $CYBERCUE_CONFIG_DIR if set; else the
// config/ folder an installed wheel carries (set once at import); else the
// source tree the build was configured from. Every default file comes from here.
extern std::string bundled_config_dir;  // written once at import, read-only after
std::string ConfigDir();
std::string DefaultExperimentFile();
std::string DefaultPlatformFile();

// The task file (config::LoadTaskConfig).
struct Config {
  config::TaskConfig cfg;
};
// The platform file (config::LoadPlatformConfig).
struct Platform {
  platform::PlatformConfig cfg;
  std::string file;
};
// A washout chain file (config::LoadChainSpec).
struct Washout {
  washout::ChainSpec spec;
  std::string file;
};
// A pilot: a pilot YAML, an identify result (file or dict) or a dict of a
// pilot's keys (config::LoadPilotFile / ParsePilotText).
struct Pilot {
  pilot::PilotParams p;
  std::string file;  // "" when not from a file
};

std::shared_ptr<Config> LoadConfig(const py::object& path);
std::shared_ptr<Platform> LoadPlatform(const py::object& path);
// A name ("classical") is a file of the shipped config/washout/; anything
// with a '/' or a .yaml/.yml suffix is a path.
std::string WashoutFile(const std::string& s);
std::shared_ptr<Washout> LoadWashout(const py::object& name_or_path);
std::shared_ptr<Pilot> LoadPilot(const py::object& o);

py::array_t<double> Vec(const std::vector<double>& v);
py::array_t<double> Vec3(const Eigen::Vector3d& v);
py::array_t<double> Joints(const std::array<Eigen::Vector3d, 6>& j);
py::dict MultisineDict(const signal::Multisine& s);
py::dict ConditionDict(const washout::Condition& c);
py::dict BlockDict(const washout::BlockSpec& b);

// omega (rad/s, any shape) -> complex128 of f(omega), same shape.
template <typename F>
py::array_t<std::complex<double>> Response(const py::object& omega, F f) {
  const Array w = Array::ensure(omega);
  if (!w) throw InputError("omega: expected numbers (rad/s)");
  std::vector<py::ssize_t> shape(w.shape(), w.shape() + w.ndim());
  py::array_t<std::complex<double>> out(shape);
  const double* in = w.data();
  std::complex<double>* o = out.mutable_data();
  for (py::ssize_t i = 0; i < w.size(); ++i) o[i] = f(in[i]);
  return out;
}

// The classes Config, Platform, Washout and Pilot, and load_config,
// load_platform, load_washout, load_pilot, config_dir.
void BindConfigObjects(py::module_& m);

}  // namespace cybercue::python
