#pragma once
// What the extension's source files share: the run file's column names, the
// resolvers of the config and platform arguments (a config object, a file, or
// None for the default), the translation of cybercue::InputError to
// ValueError, and the Expose function of each area, which module.cpp calls.
#include <pybind11/pybind11.h>

#include <array>
#include <string>

#include "config_objects.h"
#include "cybercue/config/task_config.h"
#include "cybercue/platform/platform_config.h"

namespace cybercue::python {

// The run file's columns, in the order io::WriteRunCsv writes them.
inline constexpr std::array<const char*, 20> kRunColumns = {"t",  "ft", "fd", "phi",  "e",     "phi_w",  "u",
                                                            "x",  "y",  "z",  "roll", "pitch", "yaw",    "l1",
                                                            "l2", "l3", "l4", "l5",   "l6",    "limited"};

// Arguments that take a config object or a file (None: the default).
config::TaskConfig ConfigArg(const py::object& o);
// None: the config's `platform` if given one, else the shipped platform.
platform::PlatformConfig PlatformArg(const py::object& o, const config::TaskConfig* cfg = nullptr);
// The platform's file: a Platform's own, the path given, or the shipped one.
std::string PlatformFileArg(const py::object& o);

// cybercue::InputError raises ValueError with its one-line message.
void TranslateInputError();

// The functions of each area, bound into the module.
void ExposeSim(py::module_& m);       // simulate, replay, read_run, loop (expose_sim.cpp)
void ExposePlatform(py::module_& m);  // ik, fk (expose_platform.cpp)
void ExposeFidelity(py::module_& m);  // criterion (expose_fidelity.cpp)
void ExposeIdent(py::module_& m);     // identify, frf (expose_ident.cpp)

}  // namespace cybercue::python
