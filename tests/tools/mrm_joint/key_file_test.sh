#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mrm-joint's own key file on an authenticated bench (--key-file) and the
# kept epochs of mrm-joint and mrm-master (arm_config/key_file.h,
# epoch_file.h): every bad case exits 2 naming the file before any CAN
# socket is opened, no key is ever printed, and the joint never needs the
# master's record. Usage: key_file_test.sh BIN_DIR SRC
set -u -o pipefail
bin=$1 src=$2
TMP=$(mktemp -d "${TMPDIR:-/tmp}/joint_keys.XXXXXX") || exit 1
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
cp "$src"/config/{chain_6joint,conditions,situations}.yaml .
sed 's/^  format: fd .*/  format: fd\n  authenticate: true\n  key_file: keys/' chain_6joint.yaml >auth.yaml
grep -q '^  authenticate: true' auth.yaml || { echo "FAIL: cannot make the authenticated bench"; exit 1; }
hex() { printf '%032x' "$1"; }
for n in 0 1 2 3 4 5 6; do echo "$n $(hex $((n + 1000)))"; done >keys
chmod 600 keys
fail=0
# expect STATUS FRAGMENT PROGRAM ARGS...: exit status, a fixed fragment, no key printed.
expect() {
  local want=$1 frag=$2
  shift 2
  local out rc
  out=$(timeout 30 "$@" 2>&1)
  rc=$?
  if [[ $want != any && $rc -ne $want ]] || ! grep -qF -- "$frag" <<<"$out"; then
    printf 'FAIL %s: exit %d (want %s), fragment "%s" in:\n%s\n' "$*" "$rc" "$want" "$frag" "$out"
    fail=1
  elif grep -qiE "$(hex 1000)|$(hex 1001)" <<<"$out"; then
    printf 'FAIL %s: printed a key:\n%s\n' "$*" "$out"
    fail=1
  else
    printf 'ok   %s -> %d: %s\n' "$*" "$rc" "$(head -n 1 <<<"$out")"
  fi
}
joint=("$bin/mrm-joint" --joint 1 --config auth.yaml --situation sadness)
printf '0 %s\n1 %s\n' "$(hex 1000)" "$(hex 1001)" >j1.keys
chmod 600 j1.keys
expect 2 "--key-file is required: the bench auth.yaml authenticates its bus" "${joint[@]}"
expect 2 "--key-file: key file $TMP/none.keys: missing (cannot stat it)" "${joint[@]}" --key-file "$TMP/none.keys"
cp j1.keys open.keys && chmod 644 open.keys
expect 2 "key file open.keys: permissions 0644: group or others may read it" "${joint[@]}" --key-file open.keys
printf '0 %s\n1 %s\n' "$(hex 1000)" "0123456789abcdef01" >short.keys && chmod 600 short.keys
expect 2 "key file short.keys: line 2: the key of node 1 is 18 characters, not 32 hex digits" "${joint[@]}" --key-file short.keys
printf '0 %s\n2 %s\n' "$(hex 1000)" "$(hex 1002)" >other.keys && chmod 600 other.keys
expect 2 "key file other.keys: has no key for node 1 (this joint)" "${joint[@]}" --key-file other.keys
echo "not a count" >bad.epoch
expect 2 "--epoch-file: epoch file bad.epoch: 'not a count' is not a boot count" "${joint[@]}" --key-file j1.keys --epoch-file bad.epoch
expect 2 "--key-file: the bench chain_6joint.yaml does not authenticate its bus" \
  "$bin/mrm-joint" --joint 1 --config chain_6joint.yaml --situation sadness --key-file j1.keys
# The master's record is not the joint's to read: unreadable to it, the
# joint still gets past its keys to the CAN socket (exit 3 without CAN).
chmod 644 keys
expect any "epoch file j1.keys.epoch: missing; taking the master's epoch" "${joint[@]}" --key-file j1.keys
chmod 600 keys
# The master's boot count: missing is boot 1, then 2; corrupt refused, kept.
master=("$bin/mrm-master" run --config auth.yaml --situation sadness --can vcan0 --boot-timeout 0.5)
expect any "epoch file keys.epoch: missing; this is boot 1" "${master[@]}"
[[ $(cat keys.epoch) == 1 ]] || { echo "FAIL: keys.epoch holds '$(cat keys.epoch)', not 1"; fail=1; }
expect any "boot epoch 2" "${master[@]}"
[[ $(cat keys.epoch) == 2 ]] || { echo "FAIL: keys.epoch holds '$(cat keys.epoch)', not 2"; fail=1; }
echo garbage >keys.epoch
expect 2 "epoch file keys.epoch: 'garbage' is not a boot count" "${master[@]}"
[[ $(cat keys.epoch) == garbage ]] || { echo "FAIL: a refused keys.epoch was rewritten"; fail=1; }
leftover=$(find "$TMP" -name '*.tmp' | head -n 1)
[[ -z $leftover ]] || { echo "FAIL: left $leftover"; fail=1; }
exit $fail
