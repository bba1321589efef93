#!/usr/bin/env bash
# Installs the Debian 12 packages dribble needs to build, test and benchmark.
# Idempotent: packages already present are not touched and apt is not even
# updated when nothing is missing. Must run as root (it calls apt-get).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  clang-format             # tests/format_test: the tree stays in .clang-format's layout
  libeigen3-dev            # Eigen 3.4, AutoDiff for exact Jacobians
  libsundials-dev          # CVODES and ARKODE (ERKStep); not CVODE, which clashes with CVODES
  libnlopt-dev libnlopt-cxx-dev
  coinor-libipopt-dev      # Ipopt, found through pkg-config
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libsqlite3-dev sqlite3   # the study store (issue 4)
  python3-matplotlib       # dribble plot / report figures (Debian's /usr/bin/python3)
  python3-pil              # dribble animate: GIF frames through Pillow
  chromium                 # the test that renders report.html in a real browser
  libmujoco-dev liburdfdom-dev  # the tests that load export's MJCF in MuJoCo and its URDF in urdfdom
  libopenmpi-dev openmpi-bin  # mpirun -np N dribble sweep|optimize (docs/parallel.md)
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest  # the Python module (docs/python.md)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
