#include "common.h"

#include <exception>

#include "cybercue/config/platform_file.h"
#include "cybercue/error.h"

namespace cybercue::python {

config::TaskConfig ConfigArg(const py::object& o) {
  if (py::isinstance<Config>(o)) return o.cast<const Config&>().cfg;
  return LoadConfig(o)->cfg;
}

platform::PlatformConfig PlatformArg(const py::object& o, const config::TaskConfig* cfg) {
  if (py::isinstance<Platform>(o)) return o.cast<const Platform&>().cfg;
  if (o.is_none() && cfg && !cfg->platform_file.empty()) return config::LoadPlatformConfig(cfg->platform_file);
  return LoadPlatform(o)->cfg;
}

std::string PlatformFileArg(const py::object& o) {
  if (py::isinstance<Platform>(o)) return o.cast<const Platform&>().file;
  const std::string f = PathArg(o);
  return f.empty() ? DefaultPlatformFile() : f;
}

void TranslateInputError() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cybercue::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace cybercue::python
