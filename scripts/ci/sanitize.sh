#!/usr/bin/env bash
# The sanitizer part of CI (issue 12, docs/reliability.md "Sanitizers"):
#   asan  the whole host suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset
#         host-asan, optimised, every finding fatal), except the named selection below, which
#         runs in host-release only; the script prints what it left out and why.
#   tsan  every test that runs real threads under ThreadSanitizer (preset host-tsan; the list is
#         the preset's filter, printed before the run).
# Usage: scripts/ci/sanitize.sh [asan|tsan]...   (default: both)
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
parts=("$@")
((${#parts[@]})) || parts=(asan tsan)

# Left out of the ASan run, each with its reason (docs/reliability.md, "ASan selection"); the
# script prints the list before the run:
#   (Alone|NotIdentifiable)/HiddenEffect.*, WithNonuniformity/HiddenPair.*, HiddenEffectParameters.*,
#   HiddenEffectHardCase.*  the analysis's full-size hidden-effect cases (42, about 60 s CPU each
#       under ASan: over 40 min); they run at reduced size instead: sanitize_reduced.*
#       (tests/sanitize), every effect alone and paired with nonuniformity through the same
#       simulate + diagnose code
#   reliability.HugeInputs.test_ten_million_sample_log_*  its figure is peak RSS, which ASan's
#       shadow memory and quarantine change; the binary-file and 1 MB-line cases still run
#   checks_*  source and object-code scans and cross compiles: no code of this build runs in them
#   docs.tutorial_analysis_loop  builds the repository again in a fresh copy with the release
#       preset: no sanitized code of this build runs in it
asan_exclude='^((Alone|NotIdentifiable)/HiddenEffect\..*|WithNonuniformity/HiddenPair\..*|HiddenEffect(Parameters|HardCase)\..*|'
asan_exclude+='reliability\.HugeInputs\.test_ten_million_sample_log_.*|checks_.*|docs\.tutorial_analysis_loop)$'

for part in "${parts[@]}"; do
  start=$(date +%s)
  case "$part" in
    asan)
      cmake --preset host-asan >/dev/null
      cmake --build --preset host-asan -j "$jobs"
      echo "rwtacho ci: sanitize asan: left out (run in host-release only, docs/reliability.md):"
      ctest --preset host-asan -N -R "$asan_exclude" | sed -n 's/^ *Test *#[0-9]*: /rwtacho ci:   /p'
      ctest --preset host-asan -j "$jobs" -E "$asan_exclude"
      ;;
    tsan)
      cmake --preset host-tsan >/dev/null
      cmake --build --preset host-tsan -j "$jobs" --target core_tests platform_tests sim_tests analysis_tests \
        sync_model_tests rwtacho
      echo "rwtacho ci: sanitize tsan: the tests that run real threads:"
      ctest --preset host-tsan -N | sed -n 's/^ *Test *#[0-9]*: /rwtacho ci:   /p'
      ctest --preset host-tsan -j "$jobs"
      ;;
    *) echo "scripts/ci/sanitize.sh: unknown part '$part' (asan, tsan)" >&2; exit 2 ;;
  esac
  echo "rwtacho ci: sanitize $part took $(( $(date +%s) - start )) s"
done
