# SPDX-License-Identifier: Apache-2.0
"""One row's figures from its evidence: tracking from the CSV, losses and
times to the safe state from the trace, every process's counters."""
import json
import math
import os
import re

from fault_matrix.rows import ROWS
from fault_matrix.trace import analyze_trace, read_bus


def tracking(csv_path, joints):
    """max |e| and rms e (rad), max |e_v| (rad/s) per joint over the whole CSV."""
    res = {j: [0.0, 0.0, 0.0, 0] for j in range(1, joints + 1)}
    with open(csv_path) as f:
        f.readline()
        for line in f:
            v = line.split(",")
            for j in range(1, joints + 1):
                b = 1 + 8 * (j - 1)
                e = float(v[b]) - float(v[b + 1])
                ev = float(v[b + 2]) - float(v[b + 3])
                r = res[j]
                r[0] = max(r[0], abs(e))
                r[1] += e * e
                r[2] = max(r[2], abs(ev))
                r[3] += 1
    return {j: {"max_e": r[0], "rms_e": math.sqrt(r[1] / max(r[3], 1)), "max_ev": r[2]}
            for j, r in res.items()}


def joint_sent(d, joints):
    """{joint: {cycle: torque on the wire (Nm)}} from each joint's own
    telemetry (kept by mrm-lab when a run had warnings), else None: the
    ground truth of what the joint sent, which a babbler's frame with a
    valid CRC by chance is not."""
    out = {}
    for j in range(1, joints + 1):
        p = next((os.path.join(d, w, f"joint{j}.csv") for w in os.listdir(d)
                  if w.startswith(".bus_") and os.path.exists(os.path.join(d, w, f"joint{j}.csv"))), None)
        if not p:
            return None
        with open(p) as f:
            f.readline()
            out[j] = {}
            for line in f:
                v = line.split(",")
                out[j][int(v[0])] = max(-32767, min(32767, round(float(v[4]) / 2e-5))) * 2e-5
    return out


def applied_not_sent(csv_path, cyc, joints, sent=None):
    """Rows where the amplifier's torque (mrm-sim's CSV tau, Nm) is zero by
    no rule and is no torque the joint ever sent: a torque from a frame the
    joint never sent (a babbler's, a corrupted one). The joint's sent torques:
    its own telemetry when kept, else every valid COMMAND on the trace. A set,
    not cycle by cycle: mrm-sim's rows are the SYNCs it ran (a lost SYNC is
    none, a duplicated one runs twice), which the trace cannot align exactly;
    a random torque value falls in the set by chance about 1000/65536."""
    bad = {j: 0 for j in range(1, joints + 1)}
    valid = {}
    for j in range(1, joints + 1):
        if sent is not None:
            vals = sent[j].values()
        else:
            vals = [q * 2e-5 for c in cyc.values() for q, _ in c["cmd"].get(j, [])]
        valid[j] = {round(v / 2e-5) for v in vals}
    with open(csv_path) as f:
        f.readline()
        for line in f:
            v = line.split(",")
            for j in range(1, joints + 1):
                tau = float(v[1 + 8 * (j - 1) + 4])
                if abs(tau) > 1e-12 and round(tau / 2e-5) not in valid[j]:
                    bad[j] += 1
    return bad


NMT_OFF = (0x80, 0x02, 0x81, 0x82)  # enter pre-operational, stop, reset node / communication


def safe_from_commands(cyc, counters, nmts, j):
    """Cycles from the first lost SENSOR frame of the streak to the joint's own
    first torque-off COMMAND on the trace, read from the COMMANDs alone (no
    EMCY), as "N*" (an upper bound: an earlier torque-off COMMAND may have
    been lost too); "@C*" (cycle C) when no sensor streak ends there (another
    fault: its code was in the lost EMCY); None when the trace shows no
    torque-off of the joint's own."""
    on = None  # the last cycle with an enabled COMMAND
    for c in counters:
        cmds = cyc[c]["cmd"].get(j, [])
        if not cmds:
            continue
        if any(en for _, en in cmds):
            on = c
            continue
        if on is None:
            continue
        if any(nc is not None and on <= nc <= c and cmd in NMT_OFF and node in (0, j)
               for nc, cmd, node in nmts):
            on = None  # the master turned it off
            continue
        end = c if j not in cyc[c]["sensor"] else c - 1
        s = end
        while s - 1 in cyc and j not in cyc[s - 1]["sensor"]:
            s -= 1
        if s not in cyc or j in cyc[s]["sensor"]:
            return f"@{c}*"
        return f"{c - s + 1}*"
    return None


def analyze_row(out, name, joints, n_fault):
    d = os.path.join(out, name)
    row = {"name": name}
    try:
        inner_res = json.load(open(os.path.join(d, "inner.json")))
    except (OSError, ValueError):
        return dict(row, error="no result (the boot ended before this row)")
    if "error" in inner_res:
        return dict(row, error=inner_res["error"])
    row.update(inner_res)
    lab_txt = open(os.path.join(d, "lab.txt")).read() if os.path.exists(d + "/lab.txt") else ""
    work = next((os.path.join(d, w) for w in os.listdir(d) if w.startswith(".bus_")), None)
    # What the master did to the arm (a lost node, a policy), from its log.
    mlog = open(work + "/master.log").read().splitlines() if work and os.path.exists(
        work + "/master.log") else []
    row["master_events"] = [l.replace("mrm-master: ", "") for l in mlog
                            if re.match(r"mrm-master: (node \d+: (LOST|EMCY|reboot)|policy)", l)]
    csvs = [f for f in os.listdir(d) if f.endswith(".csv")]
    if inner_res["rc"] == 0 and csvs and os.path.exists(d + "/metrics.json"):
        m = json.load(open(d + "/metrics.json"))
        row["anomalies"] = m[0].get("anomalies", {}) if m else {}
        csv_path = os.path.join(d, csvs[0])
    elif work and all(os.path.exists(os.path.join(work, f)) for f in ("sim.json", "master.json")) \
            and any(f.endswith(".csv") and not f.startswith("joint") for f in os.listdir(work)):
        # mrm-lab gave up (a master that halted the arm ends early), but every
        # process wrote its stats and mrm-sim its CSV: tabulate those.
        row["lab_failed"] = " ".join(lab_txt.strip().splitlines()[:2])
        row["anomalies"] = {}
        for f in os.listdir(work):
            if f.endswith(".json") and f != "metrics.json":
                st = json.load(open(os.path.join(work, f)))
                row["anomalies"][f[:-5]] = {k: v for k, v in st.items()
                                            if isinstance(v, int) and not isinstance(v, bool)
                                            and k not in ("joint", "cycles", "syncs", "frames",
                                                          "commands_sent", "commands_ok")}
        csv_path = os.path.join(work, next(f for f in os.listdir(work)
                                            if f.endswith(".csv") and not f.startswith("joint")))
    else:
        return dict(row, error="mrm-lab failed: " + " ".join(lab_txt.strip().splitlines()[-3:]))
    frames = read_bus(d + "/bus.log") if os.path.exists(d + "/bus.log") else []
    rec = open(d + "/record.log").read() if os.path.exists(d + "/record.log") else ""
    mm = re.search(r"\((\d+) dropped", rec)
    row["record_dropped"] = int(mm.group(1)) if mm else -1
    cyc, emcys, hbs, nmts, lat_s, lat_c = analyze_trace(frames, joints)
    counters = sorted(cyc)
    first = counters[0] if counters else 0
    last = counters[-1] if counters else -1
    row["cycles"] = len(counters)
    row["sync_lost"] = (last - first + 1) - len(counters) if counters else 0
    row["lat_sensor_max_s"] = max(lat_s, default=0.0)
    row["cycle_max_s"] = max(lat_c, default=0.0)
    row["tracking"] = tracking(csv_path, joints)
    sent = joint_sent(d, joints)
    row["amp_truth"] = "joint telemetry" if sent else "bus frames"
    row["amp_not_sent"] = applied_not_sent(csv_path, cyc, joints, sent)
    row["joints"] = {}
    for j in range(1, joints + 1):
        lost_s = [c for c in counters if j not in cyc[c]["sensor"]]
        lost_c = [c for c in counters if j not in cyc[c]["cmd"]]
        an = row["anomalies"].get(f"joint{j}", {})
        faults = [e for e in emcys if e["joint"] == j and e["fault"] != 0]
        safe = []
        inj = re.search(r"--inject-from (\d+)", ROWS[name][1]) if ROWS[name][0] == "sim" else None
        for e in faults:
            if inj:  # an injected fault: counted from the injection's first cycle
                s = int(inj.group(1))
                off = next((c for c in counters if c >= s and
                            any(not en for _, en in cyc[c]["cmd"].get(j, []))), None)
                safe.append(None if off is None else off - s + 1)
                continue
            # The streak: the cycles up to the EMCY's without a valid sensor frame.
            s = e["cycle"]
            while s - 1 in cyc and j not in cyc[s - 1]["sensor"]:
                s -= 1
            if j in cyc.get(s, {"sensor": {j}})["sensor"]:
                s = None  # the EMCY's own cycle had its frame: not a sensor streak
            off = None if s is None else next(
                (c for c in counters if c >= s and any(not en for _, en in cyc[c]["cmd"].get(j, []))), None)
            safe.append(None if off is None else off - s + 1)
        if an.get("faults", 0) and not faults:
            # The joint latched a fault but its EMCY (sent once) is not on the
            # trace: lost (the bursts swallow it). Its every COMMAND since says
            # torque off, so the trace proves the safe state all the same: the
            # first COMMAND off after one on with no NMT that turns it off
            # between them (pre-operational, stop, reset) is the joint's own.
            safe.append(safe_from_commands(cyc, counters, nmts, j))
        # Recovered: the first cycle after the fault whose COMMAND enables the
        # amplifier again (a faulted joint's heartbeat still says operational;
        # only NMT reset-node clears the fault, and NMT start enables it).
        t_fault = faults[0]["cycle"] if faults else None
        rec_at = None if t_fault is None else next(
            (c for c in counters if c > t_fault and any(en for _, en in cyc[c]["cmd"].get(j, []))), None)
        row["joints"][j] = {
            "lost_sensor": len(lost_s), "lost_cmd": len(lost_c),
            "held": an.get("held_cycles", 0), "late": an.get("late", 0),
            "rejected": an.get("rejected_frames", 0), "faults": an.get("faults", 0),
            "emcy": [(e["cycle"], hex(e["code"]), e["detail"]) for e in faults],
            "safe_cycles": safe, "recovered_at": rec_at,
        }
    row["warnings"] = [l.strip() for l in lab_txt.splitlines() if "warning" in l]
    return row
