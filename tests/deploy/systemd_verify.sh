#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The installed units are valid: `cmake --install` into a scratch root
# (DESTDIR), then `systemd-analyze verify --root` on the arm target, the
# master and a joint instance, so every ExecStart path, dependency and
# setting is checked against the installed tree, as systemd would load it.
# Usage: systemd_verify.sh BUILD
set -euo pipefail
BUILD=$1
command -v systemd-analyze >/dev/null || { echo "FAIL: systemd-analyze missing (package systemd)"; exit 1; }
ROOT=$(mktemp -d)
trap 'rm -rf "$ROOT"' EXIT
DESTDIR=$ROOT cmake --install "$BUILD" >"$ROOT.install.log" 2>&1 || {
  cat "$ROOT.install.log"; echo "FAIL: cmake --install"; exit 1; }
rm -f "$ROOT.install.log"
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$BUILD/CMakeCache.txt")
units=$ROOT$prefix/lib/systemd/system
for u in mrm-arm.target mrm-master.service mrm-joint@.service; do
  [ -f "$units/$u" ] || { echo "FAIL: $u not installed in $units"; exit 1; }
done
# No placeholder left, and every path the units name exists in the root.
if grep -n '@[A-Z_]*@' "$units"/mrm-*; then echo "FAIL: unfilled placeholder"; exit 1; fi
for p in $(grep -ho '\(/[a-z0-9._-]*\)\+/mrm-[a-z]*\b\|/etc/mrm/[a-z0-9_.]*' "$units"/mrm-* | sort -u); do
  case $p in /var/*|*/doc/*) continue ;; esac
  [ -e "$ROOT$p" ] || { echo "FAIL: a unit names $p, not installed"; exit 1; }
done
# The system's own units (sysinit.target, network-online.target, ...) beside
# ours, as on a machine with the package installed.
sysunits=$(pkg-config --variable=systemdsystemunitdir systemd 2>/dev/null || echo /lib/systemd/system)
cp -an "$sysunits"/. "$units"/ 2>/dev/null || true
# systemd's own check. The device unit of can0 does not exist on a build
# machine: that one message is expected, any other is a failure. --man=no:
# verify looks up Documentation=man: pages on this machine, not in ROOT; the
# pages are built by mrm-package, and package_lintian.sh checks that mrm-arm
# ships every page its units name.
out=$(SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no --root="$ROOT" \
  "$units/mrm-arm.target" "$units/mrm-master.service" "$units/mrm-joint@1.service" 2>&1) || true
echo "$out"
bad=$(echo "$out" | grep -v -e 'sys-subsystem-net-devices-can0.device' -e '^$' || true)
if [ -n "$bad" ]; then echo "FAIL: systemd-analyze verify reported the lines above"; exit 1; fi
echo "PASS: units verified in $prefix/lib/systemd/system"
