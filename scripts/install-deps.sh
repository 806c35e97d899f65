#!/usr/bin/env bash
# Installs every Debian 12 package cybercue needs to build, test, benchmark and plot
# (and to fuzz: clang-16 with libFuzzer, and its OpenMP that SUNDIALS' CMake config asks for;
# libmatio/libhdf5 read and write .mat and HDF5 runs; scipy and h5py write and read them in tests),
# and a Python venv under the build directory with the PyPI packages some tests
# use as foreign peers (Debian packages neither):
#   cyclonedds  -- another vendor's DDS, reads the host's --dds topics (tests/host)
#   lcm         -- LCM's own Python EventLog, reads the host's --log
#   jsbsim      -- JSBSim, a real flight model streaming FGNetFDM to the host (tests/host)
#   proxsuite   -- ProxQP's C++ headers and CMake package (cmeel.prefix), the MPC
#                  block's QP solver (CMake: cmake/proxsuite.cmake)
# Idempotent and fast when everything is present: apt is only called for missing
# packages, pip only when the venv cannot import the pinned versions.
#   scripts/install-deps.sh [BUILD_DIR]     (default: <repo>/build; venv in BUILD_DIR/pyenv)
set -euo pipefail

PKGS=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libsundials-dev libnlopt-cxx-dev
  liblcm-dev liblcm-bin libglib2.0-dev
  libfastrtps-dev fastddsgen
  libgtest-dev libgmock-dev libbenchmark-dev libyaml-cpp-dev libcli11-dev
  python3 python3-matplotlib python3-numpy python3-pip python3-venv
  libsdl2-dev openssl
  pybind11-dev python3-dev python3-pytest python3-yaml
  iproute2 util-linux
  clang-16 libclang-rt-16-dev libomp-16-dev clang-format-14
  libmatio-dev libhdf5-dev python3-scipy python3-h5py
)
# Pinned PyPI packages for the venv (all ship manylinux wheels for CPython 3.11).
PY_PKGS=(cyclonedds==11.0.1 lcm==1.5.3 jsbsim==1.3.3 proxsuite==0.8.0)

REPO=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${1:-${CYBERCUE_BUILD_DIR:-$REPO/build}}
VENV=$BUILD_DIR/pyenv

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
else
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The venv: checked by importing the pinned versions (a few hundred ms), built
# or repaired otherwise.
py_ok() {
  [ -x "$VENV/bin/python" ] && "$VENV/bin/python" - "${PY_PKGS[@]}" <<'EOF' 2>/dev/null
import sys
from importlib.metadata import version
for spec in sys.argv[1:]:
    name, want = spec.split("==")
    if version(name) != want:
        sys.exit(1)
import cyclonedds.domain, lcm  # noqa: F401  (the compiled parts load)
EOF
}
if py_ok; then
  echo "install-deps: venv $VENV has ${PY_PKGS[*]}"
else
  echo "install-deps: creating venv $VENV with ${PY_PKGS[*]}"
  mkdir -p "$BUILD_DIR"
  /usr/bin/python3 -m venv "$VENV"   # Debian's python (python3-venv), not a user-installed one
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check --only-binary=:all: "${PY_PKGS[@]}"
  py_ok || { echo "install-deps: the venv $VENV cannot import ${PY_PKGS[*]}" >&2; exit 1; }
fi
