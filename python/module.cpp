// The extension `cybercue._cybercue` behind the Python package `cybercue`
// (python/cybercue/__init__.py re-exports it): the CLI's offline
// commands as functions. Each calls the same library code as its command
// (apps/cybercue/simulate.cpp, replay.cpp, ik.cpp, fk.cpp, criterion.cpp,
// identify.cpp, frf.cpp, loop.cpp) and returns numbers in the units the
// command writes: run columns as numpy float64 arrays with angles and u in
// degrees, positions and legs in m (io::WriteRunCsv), so an array equals the
// CSV column the CLI writes bit for bit. Config objects (Config, Platform,
// Washout, Pilot; config_objects.h) hold what the library's loaders read, in
// SI units, and are accepted wherever a file is. Bad input raises ValueError with the CLI's
// one-line message (cybercue::InputError). Every call that computes for more
// than a few microseconds releases the GIL; nothing writes to stdout.
//
// This file makes the module: its doc, version and constants, then each
// area's functions from its own file: expose_sim.cpp (simulate, replay,
// read_run, loop), expose_platform.cpp (ik, fk), expose_fidelity.cpp
// (criterion), expose_ident.cpp (identify, frf), config_objects.cpp (the
// config objects and their loaders) and cue_binding.cpp (cue). What they
// share is in common.h.
#include <pybind11/pybind11.h>

#include <cstdlib>
#include <string>
#include <utility>

#include "common.h"
#include "config_objects.h"
#include "cue_binding.h"
#include "cybercue/mpc/mpc.h"

namespace py = pybind11;

PYBIND11_MODULE(_cybercue, m) {
  using namespace cybercue;
  using namespace cybercue::python;
  m.doc() =
      "cybercue: the roll-tracking task, simulated pilot, Stewart platform kinematics, Schroeder's "
      "criterion and the pilot-model identifier (docs/python.md). Units as the CLI writes them: "
      "angles and u in degrees, positions and legs in m, t in s.";
  m.attr("__version__") = CYBERCUE_VERSION;
  // Chain files with `type: mpc` load wherever a washout is accepted (as in
  // the cybercue command, apps/cybercue/chain_types.cpp).
  mpc::RegisterMpcChainType();
#if PYBIND11_VERSION_MAJOR == 2 && PYBIND11_VERSION_MINOR < 12
  // pybind11 before 2.12 reads numpy 1's dtype layout: under numpy 2 the
  // arrays it makes get zero strides, i.e. silently wrong numbers. Refuse.
  {
    const std::string np = py::str(py::module_::import("numpy").attr("__version__"));
    if (std::atoi(np.c_str()) >= 2)
      throw py::import_error("cybercue was built with pybind11 " + std::to_string(PYBIND11_VERSION_MAJOR) + "." +
                             std::to_string(PYBIND11_VERSION_MINOR) + ", which does not support numpy " + np +
                             ": use numpy < 2 (Debian's python3-numpy) or build with pybind11 >= 2.12 "
                             "(pip install . does)");
  }
#endif
  py::tuple cols(kRunColumns.size());
  for (size_t i = 0; i < kRunColumns.size(); ++i) cols[i] = kRunColumns[i];
  m.attr("RUN_COLUMNS") = cols;

  TranslateInputError();

  BindConfigObjects(m);
  ExposeSim(m);
  ExposePlatform(m);
  ExposeFidelity(m);
  ExposeIdent(m);
  // cybercue.cue (python/cue_binding.cpp), with the argument resolvers of common.h and config_objects.h.
  BindCue(m, CueArgs{[](const py::object& o) {
                       if (py::isinstance<Washout>(o)) {
                         const auto& w = o.cast<const Washout&>();
                         return std::make_pair(w.spec, w.file);
                       }
                       const auto w = LoadWashout(o);
                       return std::make_pair(w->spec, w->file);
                     },
                     [](const py::object& o) { return std::make_pair(PlatformArg(o), PlatformFileArg(o)); },
                     [] { return ConfigDir(); }});
}
