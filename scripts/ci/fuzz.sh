#!/usr/bin/env bash
# The fuzzing part of CI (issue 12, tests/fuzz/README.md): builds the libFuzzer targets with clang
# (ASan + UBSan), replays every corpus input, then fuzzes each target for RWTACHO_FUZZ_SECONDS
# (default 15; RWTACHO_FUZZ_SEED fixes libFuzzer's seed, default 0: a new seed each run, printed).
# Both gate: a corpus input that fails, or a new finding of the bounded exploration, fails the
# run. A finding's input stays in build/host-fuzz/tests/fuzz/work/<target>/artifacts/ and is
# printed in base64 in the log (a CI machine's build tree may be gone): fix it with a test that
# fails first and add the input as tests/fuzz/corpus/<target>/regress_<what>.
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
start=$(date +%s)
work=build/host-fuzz/tests/fuzz/work
cmake --preset host-fuzz -DRWTACHO_FUZZ_SECONDS="${RWTACHO_FUZZ_SECONDS:-15}" -DRWTACHO_FUZZ_SEED="${RWTACHO_FUZZ_SEED:-0}" >/dev/null
cmake --build --preset host-fuzz -j "$jobs"
rm -f "$work"/*/artifacts/* # findings of an earlier run in this tree are not this run's
status=0
# every corpus input (the regression inputs of the defects fixed so far among them)
ctest --preset host-fuzz -j "$jobs" -R '[.]replay$' || status=1
# bounded exploration from the corpus
ctest --preset host-fuzz -j "$jobs" -R '[.]run$' || status=1
# executions per target and the seeds, for docs/reliability.md
awk '/^[0-9]+\/[0-9]+ Test: /{t=$3} /^INFO: Seed: /{s=$3} /^Done [0-9]+ runs/{print "rwtacho ci: fuzz " t ": " $2 " executions, seed " s}' \
  build/host-fuzz/Testing/Temporary/LastTest.log 2>/dev/null || true
shopt -s nullglob
found=("$work"/*/artifacts/*)
if ((status != 0 || ${#found[@]} > 0)); then
  echo "*** rwtacho ci: fuzz FAILED: ${#found[@]} input(s) found a defect (kept in $work/*/artifacts/) ***"
  for f in "${found[@]}"; do
    echo "*** $f ($(stat -c %s "$f") bytes), base64:"
    base64 -w 100 "$f"
  done
  echo "rwtacho ci: fuzz took $(($(date +%s) - start)) s"
  exit 1
fi
echo "rwtacho ci: fuzz took $(($(date +%s) - start)) s"
