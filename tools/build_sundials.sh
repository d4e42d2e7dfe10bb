#!/usr/bin/env bash
# Builds SUNDIALS' CVODE (serial vector, dense, band and sparse matrices and solvers, and KLU when
# libsuitesparse-dev is installed) with CMake's Release flags into .deps/sundials of the project,
# from Debian's own source package of the installed libsundials-dev version.
#
# Why: Debian 12 builds its SUNDIALS with CMAKE_C_FLAGS=-fcommon, which replaces the
# optimization flags, so libsundials_cvode.so is -O0 code. The same source with -O3 runs the
# wiresim binary about twice as fast on small loops (README, "Performance").
#
# Runs once: a stamp in the prefix records the source version and the build options, and a
# second call with the same ones does nothing. CMakeLists.txt uses the prefix when present and
# falls back to the system library with a warning. Needs apt-get source (deb-src entries are
# added if missing; that part needs root), cmake and a C compiler.
#
# Usage: tools/build_sundials.sh [PREFIX]   (default: .deps/sundials under the project)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${1:-$root/.deps/sundials}"

. "$root/tools/debian_source.sh"
version="$(installed_version build_sundials libsundials-dev)"
klu=OFF
[ -f /usr/include/suitesparse/klu.h ] && klu=ON
options=(
  -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DCMAKE_INSTALL_LIBDIR=lib
  -DBUILD_SHARED_LIBS=ON -DBUILD_STATIC_LIBS=ON
  -DBUILD_CVODE=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF -DBUILD_IDAS=OFF
  -DBUILD_KINSOL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF
  -DEXAMPLES_ENABLE_C=OFF -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DENABLE_LAPACK=OFF
  -DENABLE_KLU="$klu" -DKLU_INCLUDE_DIR=/usr/include/suitesparse
  -DKLU_LIBRARY_DIR="/usr/lib/$(gcc -print-multiarch)"
)
build_debian_source build_sundials sundials "$version" "$prefix" "CVODE, Release, KLU $klu" \
  "${options[@]}"
