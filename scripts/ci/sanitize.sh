#!/usr/bin/env bash
# The sanitizer part of CI (issue 12, docs/reliability.md "Sanitizers"), called from scripts/test.sh:
#   asan  the host suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset host-asan,
#         -O1, every finding fatal: -fno-sanitize-recover=all, halt_on_error=1), except the named
#         selection below, which runs in host-release only; the script prints it with its reasons.
#   tsan  every test that runs real threads or a signal handler under ThreadSanitizer (preset
#         host-tsan; the list is the preset's filter, printed before the run).
# Every report is also written to build/<preset>/sanitizer-reports/ (the presets' log_path): a
# report fails the run even when it came from a child process whose exit status a test tolerated
# (a CLI test expecting exit 1 or 2, a process killed on purpose). Separate build trees, -j2.
# Usage: scripts/ci/sanitize.sh [asan|tsan]...   (default: both)
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=2
parts=("$@")
((${#parts[@]})) || parts=(asan tsan)

# Left out of the ASan run, each with its reason (docs/reliability.md, "ASan selection"):
asan_left_out=(
  '(Alone|NotIdentifiable)/HiddenEffect\..*|WithNonuniformity/HiddenPair\..*|HiddenEffect(Parameters|HardCase)\..*'
  "the analysis's full-size hidden-effect sweeps (about 60 s CPU each under ASan, over 40 min in all); the same effects run at reduced size as sanitize_reduced.*, through the same simulate + diagnose code"
  'reliability\.HugeInputs\.test_ten_million_sample_log_.*'
  "its figure is peak RSS, which ASan's shadow memory changes; the binary-file and 1 MB-line cases run"
  'checks_.*'
  'source and object-code scans and cross compiles: no code of this build runs in them'
  'docs\.tutorials'
  'builds the repository again with the release preset: no sanitized code runs in it'
  'cli\.analyze\.(Contract|Demo|HandMade)\..*|cli\.analyze\.NothingRecordedIsLost\.test_the_log_itself_is_never_modified|cli\.analyze_env\.Environment\.test_(result_does_not_depend_on_the_thread_count|timing_on_request_and_silent_otherwise|progress_line_on_a_terminal)|reliability\.KilledWriters\.test_analyze_killed_anywhere_.*'
  "full-size 'analyze --diagnose' runs (25-300 s each under ASan here, over 30 min in all); the same diagnosis code runs under ASan in sanitize_reduced.Alone/*, Engine.*, Analyze.*, and analyze's input, output and error paths in the other cli.analyze and reliability tests; the thread pool runs under TSan"
  'analysis_words\..*'
  "the report's words on 3 000-5 000-sample logs by an independent generator (its fixture runs analyze --diagnose for 280 s CPU in release, over 15 min under ASan); the same locate, structure-test, spectral-line and claim-check code runs under ASan in sanitize_reduced.Alone/* and the report tests"
  'sanitize_reduced\.WithNonuniformity/.*'
  'the 7 reduced pairs with nonuniformity (about 35 s each under ASan); every effect alone, nonuniformity among them, runs as sanitize_reduced.Alone/*'
)
# the kill tests run 3 kills per writer instead of 10 (the kill instants are what they vary)
export RELIABILITY_KILLS="${RELIABILITY_KILLS:-3}"

# fail if the run left any sanitizer report (printed whole)
check_reports() {
  local dir=$1 part=$2 f found=0
  for f in "$dir"/*; do
    [ -e "$f" ] || continue
    found=1
    echo "*** rwtacho ci: sanitize $part: REPORT $f ***"
    cat "$f"
  done
  if ((found)); then
    echo "*** rwtacho ci: sanitize $part FAILED: sanitizer reports above ***"
    return 1
  fi
}

status=0
for part in "${parts[@]}"; do
  start=$(date +%s)
  case "$part" in
    asan)
      cmake --preset host-asan >/dev/null
      cmake --build --preset host-asan -j "$jobs"
      rm -rf build/host-asan/sanitizer-reports/*
      exclude=""
      echo "rwtacho ci: sanitize asan: left out (they run in host-release; docs/reliability.md):"
      for ((i = 0; i < ${#asan_left_out[@]}; i += 2)); do
        exclude+="${exclude:+|}${asan_left_out[i]}"
        n=$(ctest --preset host-asan -N -R "^(${asan_left_out[i]})$" | sed -n 's/^Total Tests: //p')
        echo "rwtacho ci:   ${asan_left_out[i]} ($n tests): ${asan_left_out[i + 1]}"
      done
      echo "rwtacho ci:   reliability.KilledWriters.*: RELIABILITY_KILLS=$RELIABILITY_KILLS kills per writer (CI's host-release: 10)"
      ctest --preset host-asan -j "$jobs" -E "^($exclude)$" || status=1
      check_reports build/host-asan/sanitizer-reports asan || status=1
      ;;
    tsan)
      cmake --preset host-tsan >/dev/null
      cmake --build --preset host-tsan -j "$jobs" --target core_tests platform_tests sim_tests analysis_tests \
        sync_model_tests
      rm -rf build/host-tsan/sanitizer-reports/*
      echo "rwtacho ci: sanitize tsan: the tests that run real threads or a signal handler:"
      ctest --preset host-tsan -N | sed -n 's/^ *Test *#[0-9]*: /rwtacho ci:   /p'
      ctest --preset host-tsan -j "$jobs" || status=1
      check_reports build/host-tsan/sanitizer-reports tsan || status=1
      ;;
    *) echo "scripts/ci/sanitize.sh: unknown part '$part' (asan, tsan)" >&2; exit 2 ;;
  esac
  echo "rwtacho ci: sanitize $part took $(($(date +%s) - start)) s"
done
exit "$status"
