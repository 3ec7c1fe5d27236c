#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Tests of tools/with-vcan (run by ctest, label "hil").
# Usage: test_with_vcan.sh PATH/TO/with-vcan CASE
# Exit 0 = pass, 1 = fail, 77 = skipped (what the case needs is not installed).
set -u -o pipefail
WV=${1:?path to tools/with-vcan}
CASE=${2:?test case}
T=$(mktemp -d "${TMPDIR:-/tmp}/test-with-vcan.XXXXXX") || exit 1
T=$(cd "$T" && pwd -P)
trap 'rm -rf -- "$T"' EXIT

rc=
show() {
  echo "--- exit status: $rc"
  echo "--- stdout:"; cat "$T/out" 2>/dev/null
  echo "--- stderr:"; cat "$T/err" 2>/dev/null
}
fail() { echo "FAIL ($CASE): $*" >&2; show >&2; exit 1; }
skip() { echo "SKIP ($CASE): $*"; exit 77; }
# run [ENV=VALUE...] -- ARGS...: with-vcan ARGS, output in $T/out, $T/err, status in $rc.
run() {
  local envs=()
  while [[ $1 != -- ]]; do envs+=("$1"); shift; done
  shift
  env "${envs[@]}" "$WV" "$@" >"$T/out" 2>"$T/err"
  rc=$?
}
expect_rc() { [[ $rc == "$1" ]] || fail "expected exit status $1, got $rc"; }
expect_out() { [[ $(<"$T/out") == "$1" ]] || fail "stdout is not: $1"; }
expect_err_has() { grep -qF -- "$1" "$T/err" || fail "stderr does not mention: $1"; }
need_uml() {
  [[ -x /usr/bin/linux.uml && -d /usr/lib/uml/modules ]] || skip "user-mode-linux is not installed"
}

case $CASE in
  exit_status)
    run -- -- sh -c 'exit 7'
    expect_rc 7
    run -- -- true
    expect_rc 0
    ;;
  stdout_stderr)
    # Exactly the command's output: no UML console noise on either stream.
    run -- -- sh -c 'echo to-stdout; echo to-stderr >&2'
    expect_rc 0
    expect_out to-stdout
    [[ $(<"$T/err") == to-stderr ]] || fail "stderr is not exactly: to-stderr"
    ;;
  args_with_spaces)
    args=('a b' '' '  lead and trail  ' 'c"d' "it's" '$HOME' '*' $'tab\there' 'back\slash' '; exit 9')
    run -- -- printf '<%s>\n' "${args[@]}"
    expect_rc 0
    expect_out "$(printf '<%s>\n' "${args[@]}")"
    ;;
  env_and_cwd)
    cd "$T" || exit 1
    run MRM_TEST_VAR='x  y' GTEST_FILTER='Foo.*' -- -- sh -c 'printf "%s|%s|%s" "$MRM_TEST_VAR" "$GTEST_FILTER" "$(pwd -P)"'
    expect_rc 0
    expect_out "x  y|Foo.*|$T"
    ;;
  ip_link)
    run -- --iface vcan0 --iface vcan1 -- sh -c 'ip link show vcan0 && ip link show vcan1 && ip link show lo'
    expect_rc 0
    grep -qE '^[0-9]+: vcan0: <[^>]*\bUP\b' "$T/out" || fail "vcan0 is not up"
    grep -qE '^[0-9]+: vcan1: <[^>]*\bUP\b' "$T/out" || fail "vcan1 is not up"
    grep -qE '^[0-9]+: lo: <[^>]*\bUP\b' "$T/out" || fail "lo is not up"
    ;;
  cansend_candump)
    command -v candump >/dev/null && command -v cansend >/dev/null ||
      fail "candump/cansend not found: install can-utils (tools/setup-deps.sh)"
    # candump must be listening before the frame goes out: resend until it has one.
    cat >"$T/inner.sh" <<'INNER'
dump=$1
candump -n 1 vcan0 >"$dump" 2>&1 &
pid=$!
i=0
while [ ! -s "$dump" ] && [ $i -lt 100 ]; do
  cansend vcan0 123#DEADBEEF || exit 10
  sleep 0.1  # poll: resend until candump's dump holds the frame
  i=$((i + 1))
done
wait $pid || exit 11
cat "$dump"
INNER
    run -- -- sh "$T/inner.sh" "$T/dump"
    expect_rc 0
    grep -qE 'vcan0 +123 +\[4\] +DE AD BE EF' "$T/out" || fail "candump did not show 123#DEADBEEF"
    ;;
  vcan_echo_netem)
    # netem acts on vcan traffic only with vcan's echo=1 (--vcan-echo): with
    # loss 100 % none of 5 frames arrive; with the default echo=0 all do.
    # "received 0" means something only if candump was listening: it is
    # started and in the kernel's receive list before the 5 frames, and a
    # marker sent after the qdisc is gone must reach it before it stops.
    need_uml
    command -v tc >/dev/null && command -v candump >/dev/null ||
      fail "tc/candump not found: install iproute2 can-utils (tools/setup-deps.sh)"
    cat >"$T/inner.sh" <<'INNER'
receivers() { cat /proc/net/can/rcvlist_* 2>/dev/null | grep -c ' raw$'; }
tc qdisc add dev vcan0 root netem loss 100% || exit 20
before=$(receivers)
stdbuf -oL candump vcan0 >"$1" 2>&1 &
pid=$!
i=0
until [ "$(receivers)" -gt "$before" ]; do
  i=$((i + 1)); [ $i -le 200 ] || exit 22
  sleep 0.05  # poll: the kernel's receive list, until candump's socket is in it
done
for i in 1 2 3 4 5; do cansend vcan0 123#0$i || exit 21; done
tc qdisc del dev vcan0 root || exit 23
cansend vcan0 7FE#E0 || exit 24
i=0
until grep -q ' 7FE ' "$1"; do
  i=$((i + 1)); [ $i -le 200 ] || exit 25
  sleep 0.05  # poll: candump's dump, until the marker is in it
done
kill -INT $pid; wait $pid
echo "received $(grep -c ' 123 ' "$1")"
INNER
    run -- --vcan-echo -- bash "$T/inner.sh" "$T/dump"
    expect_rc 0
    expect_out "received 0"
    run -- --force-uml -- bash "$T/inner.sh" "$T/dump"
    expect_rc 0
    expect_out "received 5"
    ;;
  missing_command)
    run -- -- no-such-command-for-with-vcan --flag
    expect_rc 127
    expect_err_has "command not found: no-such-command-for-with-vcan"
    ;;
  missing_uml)
    # What a machine without user-mode-linux gets: a clear message and status 2.
    run WITH_VCAN_UML=/nonexistent/linux.uml -- --force-uml -- true
    expect_rc 2
    expect_err_has "/nonexistent/linux.uml not found"
    expect_err_has "user-mode-linux"
    ;;
  uml_boot_failure)
    need_uml
    run WITH_VCAN_UML=/bin/false -- --force-uml -- true
    expect_rc 3
    expect_err_has "stopped"
    ;;
  timeout)
    start=$SECONDS
    run -- --timeout 6 -- sleep 120  # the command: outlives the timeout
    expect_rc 124
    expect_err_has "timed out"
    ((SECONDS - start < 30)) || fail "took $((SECONDS - start)) s"
    ;;
  concurrent_uml)
    need_uml
    # Each VM says it is up (a file on the shared host fs) and waits for the
    # other's: both have vcan0 at the same time, not one after the other.
    for n in 1 2; do
      o=$((3 - n))
      "$WV" --force-uml -- sh -c "touch $T/up$n; i=0
        while [ ! -e $T/up$o ] && [ \$i -lt 1200 ]; do i=\$((i + 1)); sleep 0.05; done  # poll: the other VM's file
        [ -e $T/up$o ] && ip link show vcan0 >/dev/null && echo run$n" >"$T/out$n" 2>"$T/err$n" &
    done
    ok=1
    for n in 1 2; do wait -n || ok=0; done
    for n in 1 2; do [[ $(<"$T/out$n") == run$n ]] || ok=0; done
    ((ok)) || { cat "$T"/out? "$T"/err? >&2; rc=x; fail "two concurrent runs did not both succeed"; }
    ;;
  *)
    echo "unknown case $CASE" >&2
    exit 1
    ;;
esac
echo "PASS ($CASE)"
