#!/usr/bin/env bash
# The fuzzing part of CI (issue 12, tests/fuzz/README.md): builds the libFuzzer targets with clang
# (ASan + UBSan), replays every corpus input, then fuzzes each target for RWTACHO_FUZZ_SECONDS
# (default 15). A crash fails the run; its input is in build/host-fuzz/tests/fuzz/work/*/artifacts.
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
cmake --preset host-fuzz -DRWTACHO_FUZZ_SECONDS="${RWTACHO_FUZZ_SECONDS:-15}" >/dev/null
cmake --build --preset host-fuzz -j "$jobs"
ctest --preset host-fuzz -j "$jobs"
# executions per target, for docs/reliability.md
grep -h -E "^(Done|stat::number_of_executed_units)" build/host-fuzz/Testing/Temporary/LastTest.log 2>/dev/null | sed 's/^/rwtacho ci: fuzz /' || true
echo "rwtacho ci: fuzz took $(( $(date +%s) - start )) s"
