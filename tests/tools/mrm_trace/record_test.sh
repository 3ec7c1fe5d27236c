#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# record_test.sh WITH_VCAN MRM_TRACE DATA_DIR
# (d) `mrm-trace record` writes a log that canplayer replays frame for frame and
# python-can's CanutilsLogReader reads (skipped with a message when python3-can
# is not installed). Runs on vcan0 through tools/with-vcan.
set -uo pipefail
with_vcan=$1 trace=$2 data=$3
here=$(cd "$(dirname "$0")" && pwd)
command -v canplayer >/dev/null || { echo "SKIP: canplayer not installed (can-utils)"; exit 77; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/trace_record.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
head -n 300 "$data/sadness_adrc.log" > "$tmp/in.log"
want=$(( $(wc -l < "$tmp/in.log") + 3 ))
# Paced by what the processes say, not by sleeps: a recorder is started, and the
# frames sent, only once it says its socket is bound; it stops by itself after
# the frames it must see (--count), with --duration as the guard against a hang.
cat > "$tmp/inner.sh" <<INNER
set -u
source "$here/../../hil/inner_common.sh"
cd "$tmp"
"$trace" record --can vcan0 --out rec.log --count $want --duration 60 2>rec.err & rec=\$!
wait_for_line rec.err 'recording vcan0' 30 || exit 9
canplayer -I in.log
cansend vcan0 123##1DEADBEEF       # CAN FD with BRS
cansend vcan0 1ABCDE00#0102        # 29-bit id
cansend vcan0 7FF#R                # remote frame
wait \$rec || exit 10
[ -f rec.log ] && [ ! -e rec.log.tmp ] || exit 11
# canplayer accepts the recording: replay it and record the replay.
"$trace" record --can vcan0 --out replay.log --count $want --duration 60 2>replay.err & dump=\$!
wait_for_line replay.err 'recording vcan0' 30 || exit 13
canplayer -I rec.log || exit 12
wait \$dump || exit 14
exit 0
INNER
"$with_vcan" --timeout 150 -- bash "$tmp/inner.sh"
rc=$?
[[ $rc -eq 2 ]] && { echo "FAIL: with-vcan is missing a dependency (exit 2; tools/setup-deps.sh)"; exit 1; }
[[ $rc -eq 0 ]] || { echo "FAIL: inner script exit $rc"; cat "$tmp"/*.err 2>/dev/null; exit 1; }
frames() { awk '{print $3}' "$1"; }
fail=0
got=$(wc -l < "$tmp/rec.log")
[[ $got -eq $want ]] || { echo "FAIL: recorded $got frames, sent $want"; fail=1; }
diff <(frames "$tmp/in.log") <(frames "$tmp/rec.log" | head -n "$(wc -l < "$tmp/in.log")") >/dev/null \
  || { echo "FAIL: recorded frames differ from the played ones"; fail=1; }
grep -q ' 123##' "$tmp/rec.log" && grep -q ' 1ABCDE00#0102' "$tmp/rec.log" && grep -q ' 7FF#R' "$tmp/rec.log" \
  || { echo "FAIL: FD / extended / remote frame missing:"; tail -n 3 "$tmp/rec.log"; fail=1; }
diff <(frames "$tmp/rec.log") <(frames "$tmp/replay.log") >/dev/null \
  && echo "ok   canplayer replays the recording frame for frame ($got frames)" \
  || { echo "FAIL: canplayer's replay of the recording differs"; fail=1; }
py=""
for p in python3 /usr/bin/python3; do
  if "$p" -c 'import can' 2>/dev/null; then py=$p; break; fi
done
if [[ -z "$py" ]]; then
  echo "SKIP python-can part: python3-can is not installed (apt-get install python3-can)"
else
  n=$("$py" -c 'import can,sys; print(sum(1 for _ in can.CanutilsLogReader(sys.argv[1])))' "$tmp/rec.log") \
    || { echo "FAIL: python-can cannot read the recording"; fail=1; }
  [[ "$n" == "$got" ]] && echo "ok   python-can CanutilsLogReader read $n frames" \
    || { echo "FAIL: python-can read $n frames of $got"; fail=1; }
fi
"$trace" decode "$tmp/rec.log" | tail -n 4
exit $fail
