#!/usr/bin/env bash
# Stands in for CMAKE_CROSSCOMPILING_EMULATOR when the emulator is not installed
# (cmake/RwtachoEmulator.cmake): says what is missing and exits 77, which the cross presets'
# tests declare as SKIP_RETURN_CODE, so ctest shows them as skipped, never as passed.
echo "SKIP: cannot run $2 on this machine: $1 is not installed (scripts/setup.sh --tests installs it)" >&2
exit 77
