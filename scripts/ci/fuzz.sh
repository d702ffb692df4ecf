#!/usr/bin/env bash
# The fuzzing part of CI (issue 12, tests/fuzz/README.md): builds the libFuzzer targets with clang
# (ASan + UBSan), replays every corpus input, then fuzzes each target for RWTACHO_FUZZ_SECONDS
# (default 15). A corpus input that crashes fails the run; a crash found by the bounded
# exploration is printed loudly with its input (build/host-fuzz/tests/fuzz/work/*/artifacts).
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
cmake --preset host-fuzz -DRWTACHO_FUZZ_SECONDS="${RWTACHO_FUZZ_SECONDS:-15}" >/dev/null
cmake --build --preset host-fuzz -j "$jobs"
# every corpus input (the regression inputs of the defects fixed so far among them): gating
ctest --preset host-fuzz -j "$jobs" -R '[.]replay$'
# bounded exploration: a new finding is printed loudly with its input, but does not gate the run
# while the open findings listed in docs/reliability.md ("Open fuzz findings") are being fixed
if ! ctest --preset host-fuzz -j "$jobs" -R '[.]run$' --output-on-failure; then
  echo "*** fuzz.sh: NEW FUZZ FINDINGS (not gating, see docs/reliability.md 'Open fuzz findings'):" \
       "inputs in build/host-fuzz/tests/fuzz/work/*/artifacts ***"
  ls build/host-fuzz/tests/fuzz/work/*/artifacts/ 2>/dev/null || true
fi
# executions per target, for docs/reliability.md
grep -h -E "^(Done|stat::number_of_executed_units)" build/host-fuzz/Testing/Temporary/LastTest.log 2>/dev/null | sed 's/^/rwtacho ci: fuzz /' || true
echo "rwtacho ci: fuzz took $(( $(date +%s) - start )) s"
