#!/usr/bin/env bash
# The sanitizer part of CI (issue 12, docs/reliability.md): the whole host suite built with
# AddressSanitizer + UndefinedBehaviorSanitizer (preset host-asan, optimised, every finding fatal),
# except the label selection named in docs/reliability.md, and every test that runs real threads
# under ThreadSanitizer (preset host-tsan). Usage: scripts/ci/sanitize.sh [asan|tsan]... (default both)
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
parts=("$@")
((${#parts[@]})) || parts=(asan tsan)
for part in "${parts[@]}"; do
  start=$(date +%s)
  case "$part" in
    asan)
      cmake --preset host-asan >/dev/null
      cmake --build --preset host-asan -j "$jobs"
      # the hidden-effect sweeps and the tutorial rebuild stay in host-release only
      # (docs/reliability.md, "ASan selection")
      ctest --preset host-asan -j "$jobs" -E '(HiddenEffect|HiddenPair)\.|^docs\.'
      ;;
    tsan)
      cmake --preset host-tsan >/dev/null
      cmake --build --preset host-tsan -j "$jobs" --target core_tests platform_tests sim_tests analysis_tests sync_model_tests
      ctest --preset host-tsan -j "$jobs"
      ;;
    *) echo "scripts/ci/sanitize.sh: unknown part '$part' (asan, tsan)" >&2; exit 2 ;;
  esac
  echo "rwtacho ci: sanitize $part took $(( $(date +%s) - start )) s"
done
