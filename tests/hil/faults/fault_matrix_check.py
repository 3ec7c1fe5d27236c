#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The claims about bus faults that the fault matrix can assert (ctest faults.matrix, label hil).

  fault_matrix_check.py --build DIR --out DIR --step run|claims|tracking

run: tools/fault-matrix (one user-mode Linux boot) on the rows clean_1,
loss_1pct, sensor1_lost_10, clean_2 (ctest fixture faults.matrix.run); then
each step asserts from its rows.json (the recorded trace and every process's
counters). claims (faults.matrix.claims):
  - the clean run's noise: both clean runs fault nothing, and their tracking
    is bit-identical when neither run holds a cycle that no lost or refused
    frame explains (the lock-step bench is deterministic); only a host stall
    held past the guard (such a hold, printed) lets them differ, then by
    less than the 2x the claim allows;
  - 1 % random frame loss: frames were lost, no joint faults;
  - sustained loss of joint 1's SENSOR for 10 cycles (> N): one fault, the
    amplifier hears torque off within N+1 cycles of the first lost frame
    (counted in SYNC cycles on the trace), joint 2 does not fault, and after
    NMT reset-node + start joint 1 is operational again;
  - joint 1's sensor frozen with a valid alive counter for 100 cycles (mrm-sim's
    injection): one fault, EMCY 0x7300 detail N_frozen (sensor_frozen), the
    amplifier hears torque off within N_frozen cycles of the window's start,
    joint 2 does not fault, NMT reset-node + start recover joint 1;
  - one SENSOR frame of joint 1 with its position 0.05 rad off and a valid CRC
    (a corrupted payload the E2E checks cannot see): the joint's plausibility
    check latches velocity_limit (EMCY 0x8400) and the torque is off in that
    very cycle; NMT recovers it;
  - in every row the amplifier applied no torque that the joint did not send.
tracking (faults.matrix.tracking_1pct): at 1 % loss, max |e| and rms e within
2x of clean_1's, per joint. Exit 0 = pass, 1 = fail.
"""
import argparse, json, os, subprocess, sys

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
FAILS = []


def check(cond, what):
    print(("  ok   " if cond else "  FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--step", choices=["run", "claims", "tracking"], required=True,
                    help="run: the matrix (one boot); claims / tracking: assert on its rows.json")
    a = ap.parse_args()
    if a.step == "run":
        rows_json = os.path.join(a.out, "rows.json")
        if os.path.exists(rows_json):
            os.remove(rows_json)  # never assert on an older run's rows
        rc = subprocess.run([os.path.join(SRC, "tools", "fault-matrix"), "--build", a.build, "--out",
                             a.out, "--rows",
                             "clean_1,loss_1pct,sensor1_lost_10,sensor1_frozen,sensor1_payload,clean_2",
                             "--duration", "1", "--timeout", "1500"]).returncode
        check(rc == 0, f"tools/fault-matrix exit {rc}")
        return 1 if FAILS else 0
    try:
        rows = {r["name"]: r for r in json.load(open(os.path.join(a.out, "rows.json")))}
    except (OSError, ValueError) as e:
        check(False, f"no rows.json: {e}")
        return 1
    for name, r in rows.items():
        check("error" not in r, f"{name} ran ({r.get('error', 'ok')})")
    if FAILS:
        return 1
    n = 3  # config/bench_2joint.yaml safety.sensor_fault_cycles
    n_frozen = 50  # config/bench_2joint.yaml safety.frozen_sensor_cycles (its default)
    c1, c2, loss, sus = (rows[k] for k in ("clean_1", "clean_2", "loss_1pct", "sensor1_lost_10"))
    def unexplained_holds(c):
        return {j: max(0, x["held"] - x["lost_sensor"] - x["rejected"])
                for j, x in sorted(c["joints"].items())}

    for c in (c1, c2, loss):
        # The noise, printed not asserted: holds no lost or refused frame
        # explains (a host stall past the guard); a stall is no bench fault.
        print(f"  info {c['name']}: unexplained holds " + ", ".join(
            f"joint {j} {h}" for j, h in unexplained_holds(c).items())
            + f", longest SYNC->SENSOR {c['lat_sensor_max_s']:.3f} s")
    stalled = any(unexplained_holds(c1).values()) or any(unexplained_holds(c2).values())
    for j in ("1", "2"):
        for c in (c1, c2):
            check(c["joints"][j]["faults"] == 0, f"{c['name']} joint {j}: no fault")
        for k in ("max_e", "rms_e"):
            a1, a2 = c1["tracking"][j][k], c2["tracking"][j][k]
            if not stalled:
                check(a2 == a1, f"clean runs joint {j} {k}: {a1!r} and {a2!r} (bit-identical: "
                                "no unexplained hold in either)")
            else:
                check(a2 < 2 * a1 and a1 < 2 * a2,
                      f"clean noise joint {j} {k}: clean_2/clean_1 = {a2 / a1:.3f} (within 2x: "
                      "a host stall held a cycle)")
        lj = loss["joints"][j]
        if a.step == "claims":
            check(lj["faults"] == 0, f"1 % loss joint {j}: faults {lj['faults']} (0)")
        for k in ("max_e", "rms_e"):
            a1, al = c1["tracking"][j][k], loss["tracking"][j][k]
            if a.step == "tracking":
                check(al <= 2 * a1, f"1 % loss joint {j} {k}: {al * 1e3:.4f} mrad = {al / a1:.2f} x clean (<= 2)")
    if a.step == "tracking":
        print("FAIL" if FAILS else "PASS", flush=True)
        return 1 if FAILS else 0
    lost = sum(loss["joints"][j]["lost_sensor"] + loss["joints"][j]["lost_cmd"] for j in ("1", "2"))
    check(lost > 0, f"1 % loss: {lost} SENSOR/COMMAND frames lost on the trace (> 0: the fault acted)")
    s1, s2 = sus["joints"]["1"], sus["joints"]["2"]
    check(s1["lost_sensor"] > n, f"sustained: joint 1 lost {s1['lost_sensor']} SENSOR frames (> N = {n})")
    check(s1["faults"] == 1 and len(s1["emcy"]) == 1, f"sustained: joint 1 faults {s1['faults']}, EMCY {s1['emcy']} (1)")
    check(s1["emcy"] and s1["emcy"][0][1] == "0x8130", "sustained: EMCY code 0x8130 (sensor_timeout)")
    check(len(s1["safe_cycles"]) == 1 and s1["safe_cycles"][0] is not None and s1["safe_cycles"][0] <= n + 1,
          f"sustained: torque off {s1['safe_cycles']} cycles after the first lost frame (<= N+1 = {n + 1})")
    check(s2["faults"] == 0, f"sustained: joint 2 faults {s2['faults']} (0)")
    check(s1["recovered_at"] is not None, f"sustained: joint 1 operational again at SYNC {s1['recovered_at']} (NMT)")
    f1, f2 = rows["sensor1_frozen"]["joints"]["1"], rows["sensor1_frozen"]["joints"]["2"]
    check(f1["faults"] == 1 and len(f1["emcy"]) == 1, f"frozen: joint 1 faults {f1['faults']}, EMCY {f1['emcy']} (1)")
    check(f1["emcy"] and f1["emcy"][0][1] == "0x7300" and f1["emcy"][0][2] == n_frozen,
          f"frozen: EMCY code 0x7300 detail {n_frozen} (sensor_frozen)")
    check(len(f1["safe_cycles"]) == 1 and f1["safe_cycles"][0] is not None and f1["safe_cycles"][0] <= n_frozen,
          f"frozen: torque off {f1['safe_cycles']} cycles after the window began (<= {n_frozen})")
    check(f2["faults"] == 0, f"frozen: joint 2 faults {f2['faults']} (0)")
    check(f1["recovered_at"] is not None, f"frozen: joint 1 operational again at SYNC {f1['recovered_at']} (NMT)")
    p1, p2 = rows["sensor1_payload"]["joints"]["1"], rows["sensor1_payload"]["joints"]["2"]
    check(p1["faults"] == 1 and p1["emcy"] and p1["emcy"][0][1] == "0x8400",
          f"payload: joint 1 faults {p1['faults']}, EMCY {p1['emcy']} (1, 0x8400 velocity_limit)")
    check(p1["safe_cycles"] == [1], f"payload: torque off {p1['safe_cycles']} cycles after the frame (1)")
    check(p2["faults"] == 0, f"payload: joint 2 faults {p2['faults']} (0)")
    check(p1["recovered_at"] is not None, f"payload: joint 1 operational again at SYNC {p1['recovered_at']} (NMT)")
    for name, r in rows.items():
        check(all(v == 0 for v in r["amp_not_sent"].values()),
              f"{name}: the amplifier applied no torque the joint did not send ({r['amp_not_sent']})")
    print("FAIL" if FAILS else "PASS", flush=True)
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
