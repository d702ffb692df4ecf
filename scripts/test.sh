#!/usr/bin/env bash
# The test command: sets up a fresh Debian 12 machine, builds everything and runs every suite
# (CppUTest flight core, GoogleTest host suites, flight-rule checks, CLI and tutorial tests).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
jobs=$(nproc 2>/dev/null || echo 2)
# ccache (scripts/setup.sh --tests) as the compiler launcher of this host-release build, its cache
# in the build tree (build/ccache: a fresh clone starts empty; nothing is written to ~). The
# docs.tutorials test builds the tool again in a copy of the repository inside that build tree
# (tests/docs/CMakeLists.txt passes it this launcher); with base_dir = the repository and hash_dir
# off, its compiles are this build's, relative to the build directory: cache hits, not a second
# fresh build (docs/ci.md). CMake takes the launcher from the environment on the first configure.
launch=()
if command -v ccache > /dev/null 2>&1; then
  ccache_cmd="env;CCACHE_DIR=$PWD/build/ccache;CCACHE_BASEDIR=$PWD;CCACHE_NOHASHDIR=1;ccache"
  launch=(env "CMAKE_CXX_COMPILER_LAUNCHER=$ccache_cmd" "CMAKE_C_COMPILER_LAUNCHER=$ccache_cmd")
fi
"${launch[@]}" cmake --preset host-release
cmake --build --preset host-release -j "$jobs"
ctest --preset host-release -j "$jobs"
if ((${#launch[@]})) && [[ -d build/ccache ]]; then
  echo "rwtacho ci: ccache (host-release build, then the tutorials' copy):"
  CCACHE_DIR=$PWD/build/ccache ccache -s
fi
scripts/ci/cross.sh   # the core's CppUTest suite on Cortex-M4F/M3/M0 (qemu-system-arm) and armhf/aarch64/riscv64 (qemu-user)
scripts/ci/can-vm.sh build/host-release
scripts/ci/fuzz.sh       # libFuzzer corpus replay + bounded fuzzing (tests/fuzz/README.md)
scripts/ci/sanitize.sh   # ASan+UBSan over the host suite (heavy analysis left out or reduced, printed) and TSan over the threaded tests
