#!/usr/bin/env bash
# The test command: sets up a fresh Debian 12 machine, builds everything and runs every suite
# (CppUTest flight core, GoogleTest host suites, flight-rule checks, CLI and tutorial tests).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --tests
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset host-release
cmake --build --preset host-release -j "$jobs"
ctest --preset host-release -j "$jobs"
scripts/ci/cross.sh   # the core's CppUTest suite on Cortex-M4F/M3/M0 (qemu-system-arm) and armhf/aarch64/riscv64 (qemu-user)
scripts/ci/can-vm.sh build/host-release
scripts/ci/fuzz.sh       # libFuzzer corpus replay + bounded fuzzing (tests/fuzz/README.md)
scripts/ci/sanitize.sh   # ASan+UBSan over the host suite (heavy analysis left out or reduced, printed) and TSan over the threaded tests
