#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the Foxglove Studio layout of an arm (Layouts > Import from file).

One tab for the whole arm (every joint's tracking error, torque and
disturbance estimate side by side, the drive and NMT states, the faults, the
bridge's status) and one tab per joint (its tracking error, torques,
disturbance estimate, states and EMCY). The paths are the channels of
`mrm-bridge` and `mrm-trace export --mcap` (trace/wire_json.h, the shadow
channels of --situation: trace/shadow_joints.h); tests/npm/check_layout.js
checks every path against an exported file's channels and schemas.
usage: make_layout.py [--joints N] [--out FILE]
"""
import argparse
import json


def plot(title, paths):
    return {"title": title, "paths": [{"value": v, "enabled": True, "timestampMethod": "receiveTime",
                                       "label": label} for v, label in paths],
            "showXAxisLabels": True, "showYAxisLabels": True, "showLegend": True,
            "legendDisplay": "floating", "isSynced": True, "xAxisVal": "timestamp"}


def states(paths):
    return {"paths": [{"value": v, "timestampMethod": "receiveTime", "label": label}
                      for v, label in paths], "isSynced": True}


def split(direction, items):
    """A mosaic tree of equal parts."""
    if len(items) == 1:
        return items[0]
    half = len(items) // 2
    return {"direction": direction, "first": split(direction, items[:half]),
            "second": split(direction, items[half:]), "splitPercentage": 100 * half / len(items)}


def layout(n):
    config = {}

    def panel(kind, key, cfg):
        pid = f"{kind}!{key}"
        config[pid] = cfg
        return pid

    joints = range(1, n + 1)
    arm = split("column", [
        split("row", [
            panel("Plot", "arm_e", plot("tracking error e [rad] (shadow)",
                                        [(f"/joint{j}/shadow.e", f"j{j}") for j in joints])),
            panel("Plot", "arm_tau", plot("motor torque command [Nm]",
                                          [(f"/joint{j}/command.MotorTorque", f"j{j}") for j in joints])),
            panel("Plot", "arm_x3", plot("ESO disturbance estimate x3 [rad/s^2] (shadow)",
                                         [(f"/joint{j}/shadow.x3", f"j{j}") for j in joints])),
        ]),
        split("row", [
            panel("StateTransitions", "arm_states", states(
                [(f"/joint{j}/status_drive.DriveState_name", f"j{j} drive") for j in joints] +
                [(f"/joint{j}/heartbeat.NmtState_name", f"j{j} NMT") for j in joints])),
            panel("StateTransitions", "arm_faults", states(
                [(f"/joint{j}/status_drive.FaultCode_name", f"j{j} fault") for j in joints] +
                [(f"/joint{j}/shadow.in_step", f"j{j} shadow in step") for j in joints])),
            panel("RawMessages", "bridge_status", {"topicPath": "/bridge/status", "diffEnabled": False,
                                                   "diffMethod": "custom", "diffTopicPath": "",
                                                   "showFullMessageForDiff": False}),
        ]),
    ])
    tabs = [{"title": "Arm", "layout": arm}]
    for j in joints:
        tabs.append({"title": f"Joint {j}", "layout": split("column", [
            split("row", [
                panel("Plot", f"j{j}_e", plot(f"joint {j}: tracking error (shadow)", [
                    (f"/joint{j}/shadow.e", "e [rad]"), (f"/joint{j}/shadow.edot", "edot [rad/s]")])),
                panel("Plot", f"j{j}_tau", plot(f"joint {j}: torques [Nm]", [
                    (f"/joint{j}/command.MotorTorque", "command (bus)"),
                    (f"/joint{j}/sensor.JointTorque", "sensed joint torque (bus)"),
                    (f"/joint{j}/shadow.f_hat", "friction feed-forward (shadow)")])),
                panel("Plot", f"j{j}_x3", plot(f"joint {j}: disturbance estimate (shadow)", [
                    (f"/joint{j}/shadow.x3", "x3 [rad/s^2]")])),
            ]),
            split("row", [
                panel("Plot", f"j{j}_q", plot(f"joint {j}: position and velocity", [
                    (f"/joint{j}/sensor.Position", "q [rad] (bus)"),
                    (f"/joint{j}/shadow.velocity", "velocity estimate [rad/s] (shadow)")])),
                panel("StateTransitions", f"j{j}_states", states([
                    (f"/joint{j}/status_drive.DriveState_name", "drive state"),
                    (f"/joint{j}/heartbeat.NmtState_name", "NMT state"),
                    (f"/joint{j}/status_drive.FaultCode_name", "fault"),
                    (f"/joint{j}/command.TorqueEnable", "torque enable")])),
                panel("Table", f"j{j}_emcy", {"topicPath": f"/joint{j}/emcy"}),
            ]),
        ])})
    root = panel("Tab", "main", {"activeTabIdx": 0, "tabs": tabs})
    return {"configById": config, "globalVariables": {}, "userNodes": {},
            "playbackConfig": {"speed": 1}, "layout": root}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--joints", type=int, default=6)
    ap.add_argument("--out", default="-")
    a = ap.parse_args()
    text = json.dumps(layout(a.joints), indent=1) + "\n"
    if a.out == "-":
        print(text, end="")
    else:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
