#!/usr/bin/env bash
# Builds CppUTest (the library only) for one target from Debian's own source package, once per
# target and CI run: Debian packages CppUTest for the host and for its release architectures
# (multiarch), not for arm-none-eabi nor riscv64 in bookworm, so every target gets the same
# source build. The source comes from `apt-get source cpputest` (scripts/setup.sh --tests writes
# the deb-src line it needs).
# usage: cpputest.sh TOOLCHAIN_FILE PREFIX [CACHE_DIR]
# Bare metal (CMAKE_SYSTEM_NAME Generic): CppUTest's configure probes functions by compiling only
# (a static-library try-compile cannot link), so it "finds" fork and pthreads in newlib; they are
# declared absent. LONGLONG=ON: the core's tests compare 64-bit values.
set -euo pipefail
toolchain=$(realpath "$1") prefix=$2 cache=${3:-$(dirname "$0")/../../build/cache}
mkdir -p "$cache" "$prefix"
cache=$(realpath "$cache") prefix=$(realpath "$prefix")
if [ -f "$prefix/lib/libCppUTest.a" ]; then
  echo "cpputest.sh: $prefix already has CppUTest"
  exit 0
fi
src=$(find "$cache" -maxdepth 1 -type d -name 'cpputest-*' | head -1)
if [ -z "$src" ]; then
  (cd "$cache" && apt-get source cpputest > "$cache/apt-source.log" 2>&1) || {
    cat "$cache/apt-source.log"
    echo "cpputest.sh: 'apt-get source cpputest' failed: it needs a deb-src line (scripts/setup.sh --tests) and dpkg-dev" >&2
    exit 1
  }
  src=$(find "$cache" -maxdepth 1 -type d -name 'cpputest-*' | head -1)
fi
extra=()
if grep -q 'CMAKE_SYSTEM_NAME Generic' "$toolchain"; then
  extra+=(-DHAVE_FORK=OFF -DHAVE_PTHREAD_MUTEX_LOCK=OFF)
fi
work="$prefix.build"
rm -rf "$work"
cmake -S "$src" -B "$work" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$toolchain" -DCMAKE_BUILD_TYPE=MinSizeRel \
  -DCMAKE_INSTALL_PREFIX="$prefix" -DTESTS=OFF -DEXTENSIONS=OFF -DLONGLONG=ON -DVERBOSE_CONFIG=OFF \
  "${extra[@]}" > "$work.log" 2>&1 ||
  { cat "$work.log"; exit 1; }
cmake --build "$work" -j "${RWTACHO_JOBS:-2}" >> "$work.log" 2>&1 || { tail -40 "$work.log"; exit 1; }
cmake --install "$work" >> "$work.log" 2>&1 || { tail -20 "$work.log"; exit 1; }
rm -rf "$work"
echo "cpputest.sh: CppUTest for $(basename "$toolchain" .cmake) in $prefix"
