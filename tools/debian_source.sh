# Sourced by tools/build_sundials.sh and tools/build_muparser.sh: builds a library from Debian's
# own source package of its installed version with that package's CMake, into a prefix of the
# project. Runs once: a stamp in the prefix records the version and the options, and a second
# call with the same ones does nothing. Adds deb-src entries to the apt sources if none is
# configured (that part needs root).
#
# installed_version WHO DEV_PACKAGE: prints the installed version of DEV_PACKAGE (whose source
# package is built), or exits 1 with a message when it is not installed.
installed_version() {
  local version
  version="$(dpkg-query -W -f='${Version}' "$2" 2>/dev/null || true)"
  if [ -z "$version" ]; then
    echo "$1: $2 is not installed (tools/install_deps.sh installs it)" >&2
    exit 1
  fi
  echo "$version"
}

# build_debian_source WHO PACKAGE VERSION PREFIX WHAT CMAKE_OPTION...
#   WHO: the name messages start with; WHAT: what is built, for the message.
build_debian_source() {
  local who="$1" package="$2" version="$3" prefix="$4" what="$5"
  shift 5
  local stamp="$prefix/wiresim-build-stamp" want="$package $version; $*"
  if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
    return 0  # already built with these options
  fi
  if ! apt-cache showsrc "$package" 2>/dev/null | grep -q "^Package: $package"; then
    echo "$who: adding deb-src entries to the apt sources" >&2
    local sudo="" list=/etc/apt/sources.list.d/debian-src.sources
    [ "$(id -u)" -ne 0 ] && sudo=sudo
    printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: %s\nComponents: main\n%s\n' \
      "$(. /etc/os-release && echo "$VERSION_CODENAME")" \
      'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg' | $sudo tee "$list" >/dev/null
    $sudo apt-get update -qq
  fi
  work="$(mktemp -d "${TMPDIR:-/tmp}/$package-build.XXXXXX")"  # global: the EXIT trap removes it
  trap 'rm -rf "$work"' EXIT
  echo "$who: building $package $version ($what) into $prefix" >&2
  (cd "$work" && apt-get source -qq "$package=$version" >"$work/source.log" 2>&1) || {
    cat "$work/source.log" >&2
    echo "$who: apt-get source $package=$version failed" >&2
    exit 1
  }
  local src generator=()
  src="$(find "$work" -mindepth 1 -maxdepth 1 -type d -name "$package-*" | head -n1)"
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S "$src" -B "$work/build" "${generator[@]}" -DCMAKE_INSTALL_PREFIX="$prefix" "$@" \
    >"$work/configure.log" 2>&1 || {
    cat "$work/configure.log" >&2
    exit 1
  }
  cmake --build "$work/build" -j"$(nproc)" >"$work/build.log" 2>&1 || {
    tail -n 40 "$work/build.log" >&2
    exit 1
  }
  rm -rf "$prefix"
  cmake --install "$work/build" >"$work/install.log" 2>&1 || {
    cat "$work/install.log" >&2
    exit 1
  }
  echo "$want" >"$stamp"
  echo "$who: done" >&2
}
