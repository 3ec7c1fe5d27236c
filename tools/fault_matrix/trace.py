# SPDX-License-Identifier: Apache-2.0
"""The bus recording (candump format) read: frames, their CRC, and per SYNC
cycle which joint's SENSOR and COMMAND arrived."""
import re


def crc8h2f(data):
    crc = 0xFF
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x2F) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


def frame_ok(fid, data, n):
    return len(data) == n + 1 and crc8h2f(bytes([fid & 0xFF, fid >> 8]) + data[:n]) == data[n]


def read_bus(path):
    out = []
    for line in open(path):
        m = re.match(r"\((\d+\.\d+)\) \S+ ([0-9A-Fa-f]+)#([0-9A-Fa-f]*)", line)
        if m:
            out.append((float(m.group(1)), int(m.group(2), 16), bytes.fromhex(m.group(3))))
    return out


def analyze_trace(frames, joints):
    """Per cycle (SYNC counter): which joint's SENSOR / COMMAND for it arrived
    (valid CRC, Cycle byte = counter & 0xFF), EMCYs, heartbeats, the master's
    NMT commands, latencies."""
    cyc = {}  # counter -> {"t", "sensor": set, "cmd": {j: (torque, enable)}}
    cur = None
    emcys, hbs, nmts = [], [], []  # nmts: (cycle, command, node) of the master's NMT
    lat_sensor, lat_cycle = [], []
    last_sync_t = None
    for t, fid, d in frames:
        if fid == 0x080 and len(d) == 4:
            c = int.from_bytes(d, "little")
            if cur is not None and last_sync_t is not None:
                lat_cycle.append(t - last_sync_t)
            cur, last_sync_t = c, t
            cyc.setdefault(c, {"t": t, "sensor": set(), "cmd": {}})
            continue
        if fid == 0x000 and len(d) == 2:
            nmts.append((cur, d[0], d[1]))
            continue
        if cur is None:
            if 0x700 < fid <= 0x700 + joints:
                hbs.append((None, fid - 0x700, d[0] if d else -1))
            continue
        j = fid & 0x7F
        if 0x180 < fid <= 0x180 + joints and frame_ok(fid, d, 7) and d[5] == cur & 0xFF:
            if j not in cyc[cur]["sensor"]:
                lat_sensor.append(t - cyc[cur]["t"])
            cyc[cur]["sensor"].add(j)
        elif 0x200 < fid <= 0x200 + joints and frame_ok(fid, d, 4) and d[2] == cur & 0xFF:
            # Every valid COMMAND answering this cycle (a duplicate, or the
            # torque-off one the master's final pre-operational brings).
            cyc[cur]["cmd"].setdefault(j, []).append(
                (int.from_bytes(d[0:2], "little", signed=True), bool(d[3] & 0x10)))
        elif 0x080 < fid <= 0x080 + joints and len(d) == 8:
            emcys.append({"cycle": cur, "joint": j, "code": int.from_bytes(d[0:2], "little"),
                          "fault": d[3], "cycle_byte": d[4], "detail": int.from_bytes(d[5:8], "little")})
        elif 0x700 < fid <= 0x700 + joints and d:
            hbs.append((cur, j, d[0]))
    return cyc, emcys, hbs, nmts, lat_sensor, lat_cycle
