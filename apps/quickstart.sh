#!/usr/bin/env bash
# seepfail set-up and entry point (see README.md).
#
#   bash apps/quickstart.sh           install what is missing, build on first
#                                     use, run the default case, print where
#                                     its results are
#   bash apps/quickstart.sh test      the same set-up, then the whole test suite
#   bash apps/quickstart.sh build     set-up and build only
#
# Packages come from cmake/debian-packages.txt (Debian 12); nothing else is
# downloaded.  The build folder is build/ (override with SEEPFAIL_BUILD_DIR).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${SEEPFAIL_BUILD_DIR:-$root/build}
jobs=${SEEPFAIL_JOBS:-$(nproc)}
default_case=$root/apps/cases/staged_sheet_pile_loose.prm
default_output=$root/results/staged_sheet_pile_loose
mode=${1:-run}

say() { printf 'seepfail: %s\n' "$*" >&2; }

install_packages() {
  local wanted missing=()
  wanted=$(sed -e 's/#.*//' -e '/^[[:space:]]*$/d' "$root/cmake/debian-packages.txt" | awk '{print $1}')
  for p in $wanted; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" -ne 0 ]; then
    say "missing Debian packages: ${missing[*]}"
    say "install them as root: apt-get install ${missing[*]}"
    exit 2
  fi
  say "installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
}

configure_and_build() {
  if [ ! -f "$build/CMakeCache.txt" ]; then
    say "configuring in $build (Release)"
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
  fi
  say "building with $jobs jobs"
  cmake --build "$build" -j "$jobs"
}

# Open MPI refuses to start as root unless told; CI and fresh machines run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-$(nproc)}

case "$mode" in
  run)
    install_packages
    configure_and_build
    say "running the default case $default_case"
    "$build/apps/seepfail" run "$default_case" --output "$default_output"
    say "results: $default_output/ (summary.json lists every file)"
    ;;
  test)
    install_packages
    configure_and_build
    cd "$build"
    ctest --output-on-failure --timeout 900 -j "$jobs"
    ;;
  build)
    install_packages
    configure_and_build
    ;;
  *)
    echo "usage: bash apps/quickstart.sh [run|test|build]" >&2
    exit 2
    ;;
esac
