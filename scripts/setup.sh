#!/usr/bin/env bash
# Installs what rwtacho needs on Debian 12 (bookworm). Idempotent: installs only what is
# missing, so a machine that has everything needs neither root nor the network.
# Usage: scripts/setup.sh [--tests] [--with-lint]
#   --tests      also the bare-metal Arm cross compiler (the core's cross-build checks), the
#                CAN test VM's tools (QEMU, busybox-static, can-utils, python-can, canmatrix),
#                sigrok-cli (captures written by the real sigrok tool) and chromium (the HTML
#                report's browser test)
#                and clang with libFuzzer (the fuzz targets)
#   --with-lint  also cppcheck, clang-tidy and clang
set -euo pipefail

packages=(build-essential cmake ninja-build pkg-config
          zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev cpputest
          valgrind gnuplot-nox python3 binutils)
for arg in "$@"; do
  case "$arg" in
    --tests) packages+=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib)
             # the CAN tests: QEMU boots Debian's kernel with vcan (scripts/vm/), can-utils in it,
             # python-can and canmatrix as the independent decoders of the logs and the DBC
             packages+=(qemu-system-x86 busybox-static can-utils cpio python3-can python3-canmatrix)
             # capture tests (the real sigrok tool); the HTML report in a browser
             packages+=(sigrok-cli chromium)
             packages+=(clang libfuzzer-14-dev) ;;  # clang + libFuzzer: tests/fuzz (scripts/ci/fuzz.sh)
    --with-lint) packages+=(cppcheck clang-tidy clang) ;;  # clang: the Cortex-M0 soft-float layer of tests/checks
    *) echo "scripts/setup.sh: unknown option '$arg' (known: --tests, --with-lint)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "rwtacho setup: installing missing Debian packages: ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO=sudo
  else
    echo "error: these packages are missing and installing them needs root:" >&2
    echo "         ${missing[*]}" >&2
    echo "       run this command again as root (e.g. with sudo), or install them with" >&2
    echo "         apt-get install ${missing[*]}" >&2
    exit 1
  fi
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
if ! $SUDO apt-get -o DPkg::Lock::Timeout=900 install -y --no-install-recommends "${missing[@]}"; then
  echo "rwtacho setup: apt-get install failed; refreshing the package lists and retrying" >&2
  $SUDO apt-get -o DPkg::Lock::Timeout=900 update
  $SUDO apt-get -o DPkg::Lock::Timeout=900 install -y --no-install-recommends "${missing[@]}"
fi
