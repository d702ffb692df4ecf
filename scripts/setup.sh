#!/usr/bin/env bash
# Installs what rwtacho needs on Debian 12 (bookworm). Idempotent: installs only what is
# missing, so a machine that has everything needs neither root nor the network.
# Usage: scripts/setup.sh [--tests] [--with-lint]
#   --tests      also the cross compilers (bare-metal Arm, armhf, aarch64, riscv64), QEMU (the
#                core's suite on those targets: scripts/ci/cross.sh), a deb-src line in its own
#                file for `apt-get source cpputest` (scripts/ci/cpputest.sh), the CAN test VM's
#                tools (QEMU, busybox-static, can-utils, python-can, canmatrix), sigrok-cli
#                (captures written by the real sigrok tool), chromium (the HTML report's browser
#                test), clang with libFuzzer (the fuzz targets), clang-format (tests/checks) and
#                ccache (scripts/test.sh: the tutorial test's build reuses the host build's objects)
#   --with-lint  also cppcheck, clang-tidy and clang
set -euo pipefail

packages=(build-essential cmake ninja-build pkg-config
          zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev cpputest
          valgrind gnuplot-nox python3 binutils)
for arg in "$@"; do
  case "$arg" in
    --tests) packages+=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
                        g++-arm-linux-gnueabihf g++-aarch64-linux-gnu g++-riscv64-linux-gnu
                        qemu-system-arm qemu-user dpkg-dev)
             # the capture-step gate counts from a marker through QEMU's gdb stub (docs/targets.md)
             packages+=(gdb-multiarch)
             # the CAN tests: QEMU boots Debian's kernel with vcan (scripts/vm/), can-utils in it,
             # python-can and canmatrix as the independent decoders of the logs and the DBC
             packages+=(qemu-system-x86 busybox-static can-utils cpio python3-can python3-canmatrix)
             # capture tests (the real sigrok tool); the HTML report in a browser
             packages+=(sigrok-cli chromium)
             # clang + libFuzzer: tests/fuzz (scripts/ci/fuzz.sh)
             packages+=(clang libfuzzer-14-dev)
             # the formatting check (tests/checks/check_format.py, ctest checks_clang_format)
             packages+=(clang-format)
             # ccache: scripts/test.sh's compiler launcher for the host-release build, so that
             # docs.tutorials' build of the tool in a copy of the repository hits that build's
             # cache (build/ccache) instead of compiling everything again (docs/ci.md)
             packages+=(ccache)
             deb_src=1 ;;
    --with-lint) packages+=(cppcheck clang-tidy clang) ;;  # clang: the Cortex-M0 soft-float layer of tests/checks
    *) echo "scripts/setup.sh: unknown option '$arg' (known: --tests, --with-lint)" >&2; exit 2 ;;
  esac
done

deb_src=${deb_src:-0}
deb_src_file=/etc/apt/sources.list.d/rwtacho-deb-src.sources
need_update=0
if ((deb_src)) && ! grep -rqs '^Types:.*deb-src\|^deb-src ' /etc/apt/sources.list /etc/apt/sources.list.d/; then
  need_update=1
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0 && need_update == 0)); then
  exit 0
fi

echo "rwtacho setup: installing missing Debian packages: ${missing[*]:-none}"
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
if ((need_update)); then
  # Debian's source of CppUTest, built for each cross target (scripts/ci/cpputest.sh)
  echo "rwtacho setup: adding $deb_src_file (deb-src bookworm main) for apt-get source"
  # the same mirror the machine's own binary sources use (the first URIs/deb line that names a
  # Debian archive), so the project names no host of its own
  mirror=$(sed -n 's/^URIs:[[:space:]]*\([^[:space:]]*\/debian\)[[:space:]]*$/\1/p' /etc/apt/sources.list.d/*.sources 2>/dev/null | head -n 1)
  [[ -n $mirror ]] || mirror=$(sed -n 's/^deb[[:space:]]\+\(\[[^]]*\][[:space:]]\+\)\?\([^[:space:]]*\/debian\)[[:space:]].*/\2/p' /etc/apt/sources.list 2>/dev/null | head -n 1)
  if [[ -z $mirror ]]; then
    echo "error: no Debian mirror found in /etc/apt/sources.list{,.d/*.sources} to add a deb-src line for;" >&2
    echo "       add one by hand (deb-src <mirror> bookworm main) and run this again" >&2
    exit 1
  fi
  printf '%s\n' 'Types: deb-src' "URIs: $mirror" 'Suites: bookworm' 'Components: main' \
    'Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg' | $SUDO tee "$deb_src_file" > /dev/null
  $SUDO apt-get -o DPkg::Lock::Timeout=900 update
fi
if ((${#missing[@]} == 0)); then
  exit 0
fi
if ! $SUDO apt-get -o DPkg::Lock::Timeout=900 install -y --no-install-recommends "${missing[@]}"; then
  echo "rwtacho setup: apt-get install failed; refreshing the package lists and retrying" >&2
  $SUDO apt-get -o DPkg::Lock::Timeout=900 update
  $SUDO apt-get -o DPkg::Lock::Timeout=900 install -y --no-install-recommends "${missing[@]}"
fi
