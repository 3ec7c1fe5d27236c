#!/usr/bin/env python3
"""Writes config/mrm.dbc from the layout below (python3 tools/dbc/gen_mrm_dbc.py > config/mrm.dbc).

The layout mirrors firmware/protocol/wire_format.h by hand; the DBC agreement
test (tests/protocol/dbc_agreement_test.cc) fails if the two disagree, so edit
wire_format.h, this script and the DBC together.
"""

NODES = range(1, 7)  # joints 1..6 written out; the pattern continues to 63

NMT_CMD = {1: "start", 2: "stop", 128: "enter_pre_operational", 129: "reset_node",
           130: "reset_communication"}
NMT_STATE = {0: "boot_up", 4: "stopped", 5: "operational", 127: "pre_operational"}
DRIVE_STATE = {0: "not_ready", 1: "switch_on_disabled", 2: "ready_to_switch_on",
               3: "operation_enabled", 4: "fault_reaction", 5: "fault"}
FAULT = {0: "none", 1: "sensor_timeout", 2: "sensor_invalid", 3: "non_finite",
         4: "position_limit", 5: "velocity_limit", 6: "sync_lost", 7: "bus_off",
         8: "timing_overrun", 9: "encoder_fault", 10: "torque_sensor_fault"}
EMCY = {0x0000: "no_error", 0x2310: "current", 0x5000: "device_hardware", 0x6000: "software",
        0x6100: "software_internal", 0x7300: "sensor", 0x8100: "communication",
        0x8130: "lifeguard", 0x8140: "bus_off_recovered", 0x8200: "protocol_error",
        0x8400: "velocity_controller", 0x8500: "position_controller"}
PAGE = {0: "drive", 1: "timing"}

POS_LSB, POS_MAX = 7.7e-6, 8388607
JT_LSB, JT_MAX = 1e-3, 32767
MT_LSB, MT_MAX = 2e-5, 32767

CYCLE_CM = "Low byte of the SYNC Counter this frame answers (SYNC Counter & 0xFF)."


def fmt(x):
    s = f"{float(x):.10g}"  # 10 significant digits: exact for every factor and limit here
    return s


def sig(name, start, length, signed=False, factor=1, lo=None, hi=None, unit="", mux="",
        rx="Vector__XXX"):
    if lo is None:
        lo = -(1 << (length - 1)) if signed else 0
    if hi is None:
        hi = (1 << (length - 1)) - 1 if signed else (1 << length) - 1
    m = f" {mux}" if mux else ""
    return (f' SG_ {name}{m} : {start}|{length}@1{"-" if signed else "+"} ({fmt(factor)},0) '
            f'[{fmt(lo)}|{fmt(hi)}] "{unit}" {rx}')


def main():
    out = []
    msgs = []  # (id, name, dlc, tx, [signals], comment, cycle_ms)
    vals = []  # (id, signal, table)
    sig_cm = []  # (id, signal, text)

    msgs.append((0x000, "NMT", 2, "MASTER",
                 [sig("Command", 0, 8), sig("Node", 8, 8, hi=63)],
                 "NMT module control (CiA 301). Node 0 addresses all joints.", 0))
    vals.append((0x000, "Command", NMT_CMD))
    sig_cm.append((0x000, "Node", "Target node id 1..63, 0 = all nodes."))
    msgs.append((0x080, "SYNC", 4, "MASTER", [sig("Counter", 0, 32)],
                 "Starts each control cycle. Counter is the 32-bit cycle index, bench time = "
                 "Counter * 1 ms; wraps 4294967295 -> 0 (CANopen SYNC: 0 or 1 byte, 1..240).", 1))
    sig_cm.append((0x080, "Counter", "u32 little endian, +1 per cycle. The Cycle signals of "
                   "SENSOR, COMMAND and EMCY carry Counter & 0xFF."))

    for n in NODES:
        j = f"J{n}"
        ctrl, mod = f"CTRL_{j}", f"MODULE_{j}"
        sid = 0x180 + n
        msgs.append((sid, f"SENSOR_{j}", 8, mod, [
            sig("Position", 0, 24, True, POS_LSB, -POS_MAX * POS_LSB, POS_MAX * POS_LSB, "rad",
                rx=ctrl),
            sig("JointTorque", 24, 16, True, JT_LSB, -JT_MAX * JT_LSB, JT_MAX * JT_LSB, "Nm",
                rx=ctrl),
            sig("Cycle", 40, 8, rx=ctrl),
            sig("AliveCounter", 48, 4, rx=ctrl),
            sig("EncoderFault", 52, 1, rx=ctrl),
            sig("TorqueSensorFault", 53, 1, rx=ctrl),
            sig("AmpWatchdog", 54, 1, rx=ctrl),
            sig("Crc", 56, 8, rx=ctrl),
        ], f"Joint {n} sensor sample (TPDO1-style), answers SYNC Cycle. E2E protected.", 1))
        sig_cm.append((sid, "Position", "Joint position, encoder resolution 7.7e-6 rad; raw "
                       "-8388608 is reserved (invalid)."))
        sig_cm.append((sid, "Cycle", CYCLE_CM))
        sig_cm.append((sid, "JointTorque", "Link-side joint torque; raw -32768 reserved."))
        sig_cm.append((sid, "Crc", "CRC-8H2F (poly 0x2F, init 0xFF, xorout 0xFF) over the CAN "
                       "id (2 bytes LE) and bytes 0..6."))

        cid = 0x200 + n
        msgs.append((cid, f"COMMAND_{j}", 5, ctrl, [
            sig("MotorTorque", 0, 16, True, MT_LSB, -MT_MAX * MT_LSB, MT_MAX * MT_LSB, "Nm",
                rx=mod),
            sig("Cycle", 16, 8, rx=mod),
            sig("AliveCounter", 24, 4, rx=mod),
            sig("TorqueEnable", 28, 1, rx=mod),
            sig("Crc", 32, 8, rx=mod),
        ], f"Joint {n} motor torque command (RPDO1-style), answers SYNC Cycle. E2E "
           "protected.", 1))
        sig_cm.append((cid, "Cycle", CYCLE_CM))
        sig_cm.append((cid, "TorqueEnable", "0 = amplifier off."))
        sig_cm.append((cid, "Crc", "CRC-8H2F over the CAN id (2 bytes LE) and bytes 0..3."))

        tid = 0x280 + n
        msgs.append((tid, f"STATUS_{j}", 8, ctrl, [
            sig("Page", 52, 4, mux="M", hi=1),
            sig("DriveState", 0, 8, mux="m0", hi=5),
            sig("FaultCode", 8, 8, mux="m0", hi=10),
            sig("TorqueLimitActive", 24, 1, mux="m0"),
            sig("VelocityLimitActive", 25, 1, mux="m0"),
            sig("PositionLimitActive", 26, 1, mux="m0"),
            sig("MissedCycles", 32, 8, mux="m0"),
            sig("RejectedFrames", 40, 8, mux="m0"),
            sig("WakeLatencyP99", 0, 16, mux="m1", unit="us"),
            sig("WakeLatencyMax", 16, 16, mux="m1", unit="us"),
            sig("ComputeMax", 32, 16, mux="m1", unit="us"),
            sig("AliveCounter", 48, 4),
            sig("Crc", 56, 8),
        ], f"Joint {n} status, one page per frame, pages alternate. E2E protected.", 100))
        vals.append((tid, "Page", PAGE))
        vals.append((tid, "DriveState", DRIVE_STATE))
        vals.append((tid, "FaultCode", FAULT))
        sig_cm.append((tid, "FaultCode", "Latched fault; cleared by NMT reset node."))
        sig_cm.append((tid, "MissedCycles", "Saturates at 255."))
        sig_cm.append((tid, "RejectedFrames", "Saturates at 255."))

        eid = 0x080 + n
        msgs.append((eid, f"EMCY_{j}", 8, ctrl, [
            sig("ErrorCode", 0, 16),
            sig("ErrorRegister", 16, 8),
            sig("FaultCode", 24, 8, hi=10),
            sig("Cycle", 32, 8),
            sig("Detail", 40, 24),
        ], f"Joint {n} emergency (CiA 301 EMCY), event driven, not CRC protected.", 0))
        sig_cm.append((eid, "Cycle", "SYNC Counter & 0xFF at the fault."))
        vals.append((eid, "ErrorCode", EMCY))
        vals.append((eid, "FaultCode", FAULT))

        hid = 0x700 + n
        msgs.append((hid, f"HEARTBEAT_{j}", 1, ctrl, [sig("NmtState", 0, 8)],
                     f"Joint {n} heartbeat (CiA 301).", 100))
        vals.append((hid, "NmtState", NMT_STATE))

    nodes = ["MASTER"] + [f"CTRL_J{n}" for n in NODES] + [f"MODULE_J{n}" for n in NODES]
    out.append('VERSION "mrm 1"')
    out.append("")
    out.append("NS_ :")
    for k in ["CM_", "BA_DEF_", "BA_", "VAL_", "BA_DEF_DEF_"]:
        out.append(f"\t{k}")
    out.append("")
    out.append("BS_:")
    out.append("")
    out.append("BU_: " + " ".join(nodes))
    out.append("")
    for mid, name, dlc, tx, sigs, _, _ in msgs:
        out.append(f"BO_ {mid} {name}: {dlc} {tx}")
        out.extend(sigs)
        out.append("")
    out.append('CM_ "Modular robot manipulator joint bus, classic CAN 1 Mbit/s, 1 kHz SYNC. '
               'Generated by tools/dbc/gen_mrm_dbc.py. Joints 1..6 are written out; the '
               'pattern continues to node 63: EMCY 0x80+N, SENSOR 0x180+N, COMMAND 0x200+N, '
               'STATUS 0x280+N, HEARTBEAT 0x700+N. See firmware/protocol/PROTOCOL.md.";')
    out.append('CM_ BU_ MASTER "SYNC producer and NMT master.";')
    for n in NODES:
        out.append(f'CM_ BU_ CTRL_J{n} "Joint {n} controller process.";')
        out.append(f'CM_ BU_ MODULE_J{n} "Joint {n} sensor board and amplifier (or its '
                   'simulation).";')
    for mid, _, _, _, _, comment, _ in msgs:
        out.append(f'CM_ BO_ {mid} "{comment}";')
    for mid, s, text in sig_cm:
        out.append(f'CM_ SG_ {mid} {s} "{text}";')
    out.append('BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;')
    out.append('BA_DEF_DEF_ "GenMsgCycleTime" 0;')
    for mid, _, _, _, _, _, cycle in msgs:
        if cycle:
            out.append(f'BA_ "GenMsgCycleTime" BO_ {mid} {cycle};')
    for mid, s, table in vals:
        entries = " ".join(f'{k} "{v}"' for k, v in sorted(table.items(), reverse=True))
        out.append(f"VAL_ {mid} {s} {entries} ;")
    print("\n".join(out))


if __name__ == "__main__":
    main()
