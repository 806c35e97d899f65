// ik and fk: the Stewart platform's inverse and forward kinematics on rows
// of six numbers, as `cybercue ik` and `cybercue fk`.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "common.h"
#include "config_objects.h"
#include "cybercue/error.h"
#include "cybercue/io/number.h"
#include "cybercue/platform/stewart.h"
#include "cybercue/units.h"

namespace cybercue::python {
namespace {

// Rows of six finite numbers: an (N, 6) array, or one row of 6 (then the
// result is one row too).
struct Rows6 {
  Array a;
  bool single = false;
  py::ssize_t n = 0;
};
Rows6 ToRows6(const py::object& o, const char* what) {
  Rows6 r;
  r.a = Array::ensure(o);
  if (!r.a) throw InputError(std::string(what) + ": expected an array of 6 numbers per row");
  if (r.a.ndim() == 1 && r.a.shape(0) == 6) {
    r.single = true;
    r.n = 1;
  } else if (r.a.ndim() == 2 && r.a.shape(1) == 6) {
    r.n = r.a.shape(0);
  } else {
    throw InputError(std::string(what) + ": expected shape (6,) or (N, 6)");
  }
  const double* d = r.a.data();
  for (py::ssize_t i = 0; i < r.n * 6; ++i)
    if (!std::isfinite(d[i]))
      throw InputError(std::string(what) + ": row " + std::to_string(i / 6) + ", column " + std::to_string(i % 6) +
                       " is not a finite number");
  return r;
}

py::array Shaped(Array out, bool single) {
  if (single) return out.reshape({6});
  return out;
}

py::array Ik(const py::object& poses, const py::object& platform) {
  const Rows6 in = ToRows6(poses, "poses");
  const auto cfg = PlatformArg(platform);
  const platform::StewartPlatform sp(cfg.geometry);
  Array out({in.n, py::ssize_t{6}});
  long outside = 0;
  {
    const double* v = in.a.data();
    double* l = out.mutable_data();
    py::gil_scoped_release free;
    for (py::ssize_t r = 0; r < in.n; ++r) {
      const double* p = v + r * 6;
      platform::Pose q;
      q << p[0], p[1], p[2], p[3] * kDegToRad, p[4] * kDegToRad, p[5] * kDegToRad;
      const auto legs = sp.InverseKinematics(q);
      if (!sp.InRange(legs)) ++outside;
      for (int i = 0; i < 6; ++i) l[r * 6 + i] = legs[i];
    }
  }
  if (outside)
    PyErr_WarnEx(
        PyExc_UserWarning,
        (std::to_string(outside) + " of " + std::to_string(in.n) + " poses need legs outside leg_length").c_str(), 1);
  return Shaped(out, in.single);
}

py::array Fk(const py::object& lengths, const py::object& platform) {
  const Rows6 in = ToRows6(lengths, "lengths");
  const std::string file = PlatformFileArg(platform);
  const auto cfg = PlatformArg(platform);
  const platform::StewartPlatform sp(cfg.geometry);
  const auto& g = cfg.geometry;
  const double* v = in.a.data();
  // The CLI's checks, row by row, before anything is computed.
  for (py::ssize_t r = 0; r < in.n; ++r)
    for (int i = 0; i < 6; ++i) {
      const double l = v[r * 6 + i];
      if (!(l >= g.leg_min && l <= g.leg_max))
        throw InputError("lengths: " + (in.single ? std::string() : "row " + std::to_string(r) + ": ") + "l" +
                         std::to_string(i + 1) + " = " + io::FormatNumber(l) + " m is outside leg_length [" +
                         io::FormatNumber(g.leg_min) + ", " + io::FormatNumber(g.leg_max) + "] m of " + file);
    }
  Array out({in.n, py::ssize_t{6}});
  double* q = out.mutable_data();
  py::ssize_t failed_row = -1;
  platform::FkResult failed{};
  {
    py::gil_scoped_release free;
    for (py::ssize_t r = 0; r < in.n; ++r) {
      platform::Legs l;
      for (int i = 0; i < 6; ++i) l[i] = v[r * 6 + i];
      // From neutral for every row, as `cybercue fk` does: rows do not
      // depend on each other or on their order.
      const auto res = sp.ForwardKinematics(l, platform::Pose::Zero());
      if (!res.ok()) {
        failed_row = r;
        failed = res;
        break;
      }
      for (int i = 0; i < 6; ++i) q[r * 6 + i] = i < 3 ? res.pose[i] : res.pose[i] / kDegToRad;
    }
  }
  if (failed_row >= 0)
    throw InputError((in.single ? std::string() : "lengths: row " + std::to_string(failed_row) + ": ") +
                     "forward kinematics from neutral failed: " + std::string(platform::FkStatusName(failed.status)) +
                     " (residual " + io::FormatNumber(failed.residual) + " m after " +
                     std::to_string(failed.iterations) + " iterations); these lengths have no nearby pose");
  return Shaped(out, in.single);
}

}  // namespace

void ExposePlatform(py::module_& m) {
  m.def("ik", &Ik, py::arg("poses"), py::arg("platform") = py::none(),
        "Inverse kinematics, as `cybercue ik`: poses (N, 6) or (6,) of x,y,z (m), roll,pitch,yaw\n"
        "(deg) -> leg lengths l1..l6 (m), same shape; platform: a Platform or a file. Warns\n"
        "(UserWarning) when legs leave leg_length.");
  m.def("fk", &Fk, py::arg("lengths"), py::arg("platform") = py::none(),
        "Forward kinematics, as `cybercue fk`: lengths (N, 6) or (6,) in m -> poses x,y,z (m),\n"
        "roll,pitch,yaw (deg), each row solved from the neutral pose. ValueError when a length is\n"
        "outside leg_length or the solver fails.");
}

}  // namespace cybercue::python
