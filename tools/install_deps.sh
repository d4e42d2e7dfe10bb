#!/usr/bin/env bash
# Installs the Debian packages wiresim needs, if any is missing. Run as root (or with sudo).
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libsundials-dev libyaml-cpp-dev libyaml-dev libmuparser-dev
          libcli11-dev libgtest-dev libbenchmark-dev gnuplot-nox
          nlohmann-json3-dev python3-jsonschema python3-yaml python3-pil nettle-dev graphviz
          pybind11-dev python3-dev python3-numpy)
packages+=(libsuitesparse-dev)  # KLU for the optimized CVODE (tools/build_sundials.sh)
packages+=(libopenmpi-dev)  # optional MPI: mpirun -n K wiresim sweep (found by CMake's FindMPI)
# Only the test suite (tools/test.sh passes --test): a headless browser for the report page,
# pytest for the Python bindings.
[ "${1:-}" = "--test" ] && packages+=(chromium python3-pytest python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# The optimized CVODE in .deps/sundials (once; cached). Without it CMake falls back to Debian's
# unoptimized library with a warning, so a failure here does not stop the build.
"$(dirname "$0")/build_sundials.sh" ||
  echo "install_deps: warning: the optimized SUNDIALS was not built; using the system library" >&2
"$(dirname "$0")/build_muparser.sh" ||  # muparser as a static archive (.deps/muparser; start-up)
  echo "install_deps: warning: the static muparser was not built; using the shared library" >&2
