#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs, from Debian's packages, whatever this project needs and the
# machine lacks; does nothing when everything is there. Debian 12 (bookworm).
#   tools/setup-deps.sh           build + test + bench dependencies
set -euo pipefail

packages=(
  # build
  build-essential cmake pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libssl-dev
  # AES-128-CMAC of the authenticated frames (firmware/auth)
  libmbedtls-dev
  # a real vcan0 on a kernel without CAN: user-mode Linux (tools/with-vcan)
  user-mode-linux kmod iproute2 can-utils
  # loop timing yardstick (tools/loop-latency), plots (tools/make-report), trace interop tests
  rt-tests gnuplot-nox python3 python3-can jq clang-format
  # instruction counts per simulated cycle (tools/cycle-cost)
  valgrind
  # the module family's generator (tools/gen_family.py)
  python3-yaml
  # sanitizer builds and libFuzzer targets (presets asan / tsan, tests/fuzz):
  # the compiler, its sanitizer + libFuzzer runtimes, llvm-symbolizer for the reports
  clang-14 libclang-rt-14-dev llvm-14
  # the firmware on a Cortex-M7, run in an emulator (firmware/mcu, ctest -L mcu)
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  # the Debian packages (dpkg-shlibdeps), their manual pages (help2man), their
  # check (lintian) and their units' check (systemd-analyze verify)
  dpkg-dev help2man lintian systemd
  # independent references of the tests: Orocos KDL for the plant's rigid-body
  # terms (tests/dynamics_reference), numpy for the second control law
  liborocos-kdl-dev python3-numpy
  # the second reference of the plant and its peer simulator (mujoco_peer/, mrm-peer-bench)
  libmujoco-dev
  # live telemetry and logs for Foxglove (bridge/, mcap/): WebSocket server, CRC32, node for the npm clients
  libwebsockets-dev zlib1g-dev nodejs
)

# The npm packages the Foxglove tests read MCAP and talk to the bridge with
# (tests/npm/package-lock.json), installed into tests/npm/node_modules.
npm_deps() {
  local dir
  dir="$(cd "$(dirname "$0")/.." && pwd)/tests/npm"
  if [ "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]; then return 0; fi
  if ! command -v npm >/dev/null 2>&1; then
    ${sudo_cmd[@]+"${sudo_cmd[@]}"} apt-get install -y -qq --no-install-recommends npm
  fi
  echo "setup-deps: npm ci in $dir"
  (cd "$dir" && npm ci --no-audit --no-fund --silent)
}
sudo_cmd=()

# The Cortex-M7 image compiles mbedTLS from Debian's source package
# (firmware/mcu/mcu_build.cmake): a deb-src entry, then apt-get source into
# /usr/src/mbedtls.
mbedtls_source() {
  if compgen -G "/usr/src/mbedtls/mbedtls-*/library/cmac.c" >/dev/null; then return 0; fi
  local list=/etc/apt/sources.list.d/debian-src.sources
  if ! grep -rqs "deb-src" /etc/apt/sources.list /etc/apt/sources.list.d/; then
    printf '%s\n' "Types: deb-src" "URIs: http://deb.debian.org/debian" \
      "Suites: bookworm bookworm-updates" "Components: main" \
      "Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg" |
      ${sudo_cmd[@]+"${sudo_cmd[@]}"} tee "$list" >/dev/null
    ${sudo_cmd[@]+"${sudo_cmd[@]}"} apt-get update -qq
  fi
  echo "setup-deps: apt-get source mbedtls into /usr/src/mbedtls"
  ${sudo_cmd[@]+"${sudo_cmd[@]}"} mkdir -p /usr/src/mbedtls
  (cd /usr/src/mbedtls && ${sudo_cmd[@]+"${sudo_cmd[@]}"} apt-get source -qq mbedtls)
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-deps: all ${#packages[@]} packages present"
  npm_deps
  mbedtls_source
  exit 0
fi
echo "setup-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "setup-deps: not root and no sudo: install as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq || echo "setup-deps: apt-get update failed; trying the cached lists" >&2
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_deps
mbedtls_source
