#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""make_lagging_trace.py IN OUT [--joint N] [--gap-ms G] [--slow-ms S] [--slow-frames K]
                         [--fast-ms F] [--jitter-ms J] [--pause-after P --pause-ms X]

Turns a bench trace of `mrm-trace synth` into the recording that
tests/tools/mrm_trace/joint_replay_test.sh makes when the live joint lags behind the
player: canplayer sends the bench master's and joint N's sensor board's frames
(NMT, SYNC, SENSOR N) one every G ms, and joint N handles its input frames in
order, each S ms of work for the first K of them and F ms after that; every
frame the joint sent in the synth trace (COMMAND, STATUS, heartbeat, EMCY)
goes on the bus right after the joint has handled the input frame that
preceded it there, and what the joint sent after its last input (its SYNC
timeout reaction, its exit) keeps its delay after that input. The other
joints' frames are dropped, as joint_replay_test.sh filters them.

The joint's frames are the firmware's own (taken unchanged from the synth
trace); only their place and stamp in the log change. So `mrm-trace resim`
must find the recording identical, whatever the lag. With S > G the joint
falls behind by hundreds of cycles, so the 8-bit cycle byte of a late answer
meets the same byte of a newer cycle's SYNC, and the player's last SYNC is
more than sync_timeout_s older than the joint's last answers: the two flaws
of resim's first driver model. The script counts the places where a late answer's cycle byte
equals the byte of a newer SYNC whose sample is not on the bus yet, and the
player's silences longer than --sync-timeout-s, and exits 1 when the trace
has none of either (it would not test what it is for).
"""
import argparse, re, sys

LINE = re.compile(r"^\((\d+)\.(\d{6})\) (\S+) ([0-9A-Fa-f]+)#(\S*)$")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--joint", type=int, default=1)
    ap.add_argument("--gap-ms", type=float, default=10.0)
    ap.add_argument("--slow-ms", type=float, default=20.0)
    ap.add_argument("--slow-frames", type=int, default=1800)
    ap.add_argument("--fast-ms", type=float, default=1.0)
    ap.add_argument("--jitter-ms", type=float, default=8.0)
    ap.add_argument("--pause-after", type=int, default=0, help="0: no pause")
    ap.add_argument("--pause-ms", type=float, default=0.0)
    ap.add_argument("--sync-timeout-s", type=float, default=2.0,
                    help="the bench's safety.sync_timeout_s (for the check only)")
    a = ap.parse_args()
    n = a.joint
    inputs = {0x000, 0x080, 0x180 + n}
    outputs = {0x200 + n, 0x280 + n, 0x700 + n, 0x080 + n}
    frames = []  # (t_us, id, text)
    for no, line in enumerate(open(a.inp), 1):
        line = line.strip()
        if not line:
            continue
        m = LINE.match(line)
        if not m:
            sys.exit(f"make_lagging_trace.py: {a.inp}:{no}: not a candump -L line: {line!r}")
        frames.append((int(m.group(1)) * 1_000_000 + int(m.group(2)), int(m.group(4), 16),
                       m.group(3), m.group(4) + "#" + m.group(5)))
    if not frames:
        sys.exit(f"make_lagging_trace.py: {a.inp}: no frames")
    t0 = frames[0][0]
    gap, out = round(a.gap_ms * 1000), []
    i_in, h, last_in_t, after = 0, 0, None, 0  # after: frames sent since the last input
    lcg, pause = 12345, 0
    for (t, fid, iface, text) in frames:
        if fid in inputs:
            if a.pause_after and i_in == a.pause_after:
                pause = round(a.pause_ms * 1000)
            arrival = t0 + i_in * gap + pause
            lcg = (1103515245 * lcg + 12345) % 2**31
            work = (a.slow_ms if i_in < a.slow_frames else a.fast_ms) + a.jitter_ms * lcg / 2**31
            h = max(arrival, h) + round(work * 1000)
            out.append((arrival, 0, iface, text))
            i_in += 1
            last_in_t, after = t, 0
        elif fid in outputs:
            after += 1
            when = t if last_in_t is None else h + (t - last_in_t)
            out.append((when, after, iface, text))
    out.sort(key=lambda x: (x[0], x[1]))
    with open(a.out, "w") as f:
        prev = 0
        for (t, _, iface, text) in out:
            t = max(t, prev + 1)  # candump stamps never go back
            prev = t
            f.write(f"({t // 1_000_000}.{t % 1_000_000:06d}) {iface} {text}\n")
    # What the trace is for: late answers carrying the byte of a newer cycle
    # that waits for its sample, and silences of the player.
    collisions, silences, answers, syncs, sync_t, sample_seen = 0, 0, 0, [], None, True
    for (t, _, iface, text) in out:
        fid, data = int(text.split("#")[0], 16), bytes.fromhex(text.split("#")[1])
        if fid == 0x080:
            if sync_t is not None and t - sync_t > a.sync_timeout_s * 1e6:
                silences += 1
            syncs.append(int.from_bytes(data[0:4], "little"))
            sync_t, sample_seen = t, False
        elif fid == 0x180 + n:
            sample_seen = True
        elif fid == 0x200 + n:
            if (syncs and not sample_seen and answers < len(syncs) - 1
                    and data[2] == syncs[-1] & 0xFF):
                collisions += 1
            answers += 1
    print(f"make_lagging_trace.py: {i_in} input frames every {a.gap_ms} ms, joint {n} "
          f"done {(h - (t0 + (i_in - 1) * gap + pause)) / 1e6:.2f} s after the player's last "
          f"frame; {collisions} late answers with a newer pending cycle's byte, {silences} "
          f"player silences > {a.sync_timeout_s} s")
    if collisions == 0 and silences == 0:
        sys.exit("make_lagging_trace.py: the trace has neither: change --slow-ms / --jitter-ms")


if __name__ == "__main__":
    main()
