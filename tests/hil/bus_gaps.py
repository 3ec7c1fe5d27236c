#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The longest waits of a lock-step bus run, from a candump log's kernel
timestamps: what the wall-clock guards of the bench must cover.
  bus_gaps.py LOG
Per cycle (SYNC c): SYNC c to the first SENSOR of the last node to get one
(the joints' sensor_deadline_s), SYNC c to the first COMMAND of the last
node to send one (the simulator's and master's lockstep_timeout_s), SYNC c
to SYNC c+1 (the joints' sync_timeout_s). Later frames of a node in the
cycle (a torque-off COMMAND on stop) are not answers.
Prints the maxima in ms with the cycle where each happened. Exit 2 on a log
without SYNC frames."""
import re
import sys

SYNC, SENSOR, COMMAND = 0x080, 0x180, 0x200  # config/mrm.dbc's base ids (+ node)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: bus_gaps.py LOG")
    pat = re.compile(r"^\((\d+\.\d+)\) \S+ ([0-9A-Fa-f]{3})#")
    cycles = []  # [t_sync, {node: first SENSOR}, {node: first COMMAND}]
    for ln in open(sys.argv[1]):
        m = pat.match(ln)
        if not m:
            continue
        t, cid = float(m.group(1)), int(m.group(2), 16)
        if cid == SYNC:
            cycles.append([t, {}, {}])
        elif cycles and SENSOR < cid < SENSOR + 64:
            cycles[-1][1].setdefault(cid - SENSOR, t)
        elif cycles and COMMAND < cid < COMMAND + 64:
            cycles[-1][2].setdefault(cid - COMMAND, t)
    nodes = set().union(*(c[1].keys() for c in cycles)) if cycles else set()
    # The last node's first frame, in cycles where every node got one.
    cycles = [[c[0], max(c[1].values()) if set(c[1]) == nodes else None,
               max(c[2].values()) if nodes and set(c[2]) == nodes else None] for c in cycles]
    if not cycles:
        print(f"bus_gaps.py: {sys.argv[1]}: no SYNC frame", file=sys.stderr)
        return 2

    def worst(pairs):
        w = [((b - a) * 1e3, i) for i, (a, b) in enumerate(pairs) if b is not None]
        return f"{max(w)[0]:.1f} ms (cycle {max(w)[1]})" if w else "none"
    print(f"longest waits over {len(cycles)} cycles: SYNC->SENSOR "
          f"{worst([(c[0], c[1]) for c in cycles])}, SYNC->COMMAND "
          f"{worst([(c[0], c[2]) for c in cycles])}, SYNC->SYNC "
          f"{worst([(a[0], b[0]) for a, b in zip(cycles, cycles[1:])])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
