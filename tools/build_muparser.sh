#!/usr/bin/env bash
# Builds muparser as a static, position-independent archive into .deps/muparser of the project,
# from Debian's own source package of the installed libmuparser-dev version, without OpenMP.
#
# Why: Debian ships muparser only as a shared library, built with OpenMP, so every wiresim
# process loaded libmuparser, libgomp and, through them, the shared C++ runtime. With this
# archive the wiresim executable links muparser, libstdc++ and libgcc statically and loads only
# libc and libm: a whole `wiresim run` of the TWBMR loop drops from 12.1 M to 9.7 M instructions
# and 280 to 229 page faults (README, "Start-up and the whole process"). wiresim evaluates one
# expression at a time, so it never used muparser's OpenMP (bulk mode only).
#
# Runs once (tools/debian_source.sh: a stamp records the version and options). CMakeLists.txt
# uses the archive when present and Debian's shared library otherwise. Needs apt-get source,
# cmake and a C++ compiler.
#
# Usage: tools/build_muparser.sh [PREFIX]   (default: .deps/muparser under the project)
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
prefix="${1:-$root/.deps/muparser}"

. "$root/tools/debian_source.sh"
version="$(installed_version build_muparser libmuparser-dev)"
options=(
  -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_POSITION_INDEPENDENT_CODE=ON
  -DCMAKE_INSTALL_LIBDIR=lib
  -DBUILD_SHARED_LIBS=OFF -DENABLE_OPENMP=OFF -DENABLE_SAMPLES=OFF -DENABLE_WIDE_CHAR=OFF
)
build_debian_source build_muparser muparser "$version" "$prefix" "static, no OpenMP" \
  "${options[@]}"
