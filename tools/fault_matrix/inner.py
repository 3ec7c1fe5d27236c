# SPDX-License-Identifier: Apache-2.0
"""Inside user-mode Linux: each row's faults set up (tc, cangen, NMT at SYNC
counters), the bench run by mrm-lab, its evidence kept under OUT/<row>/."""
import json
import os
import re
import select
import shutil
import socket
import struct
import subprocess
import threading
import time


def sh(cmd, **kw):
    return subprocess.run(cmd, shell=True, **kw)


class TcBatch:
    """One `tc -force -batch -` started before the run; a change is one line
    written to it. Starting a tc at the SYNC counter took up to ~2 s inside
    a loaded UML (fork + exec + the dynamic loader); a running tc reads its
    line and sends one netlink message."""

    def __init__(self):
        self.p = subprocess.Popen(["tc", "-force", "-batch", "-"], stdin=subprocess.PIPE, text=True)

    def __call__(self, line):
        self.p.stdin.write(line + "\n")
        self.p.stdin.flush()

    def close(self):
        self.p.stdin.close()
        return self.p.wait(30)


# ---- inside UML ----------------------------------------------------------------


class SyncWatch(threading.Thread):
    """Reads SYNC (and the watched ids) on vcan0; runs actions at given counters.

    actions: [(delay, name, fn[, mode])], the first at SYNC `first`. An action
    runs once `delay` more SYNCs have been read since the previous action ran;
    marked "lost", once `delay` more cycles have lost `lost_id`'s frame: a
    SYNC followed by the next SYNC with no `lost_id` frame between them,
    counted on what the bus delivered. That makes a loss window as long in
    lost frames as the row says, however late the kernel applied the tc
    change (a helper's matrix run at load 8 saw it ~490 cycles late, and a
    window counted in SYNCs then lost 3 frames, not 10). Marked "boot", once
    `delay` more boot-up heartbeats of `boot_id` have come: NMT start after
    NMT reset-node waits for the node to be back, however long that takes.

    Frames are read in bounded batches and the actions checked after each: a
    recv inside a loaded UML takes milliseconds, so while the bench runs fast
    the queue never empties, and a drain to empty before the check (as this
    was) ran 8 s past its action: NMT reset came at SYNC 969 of a 1000-cycle
    run, 658 SYNCs after the window it followed.
    """

    BATCH = 32  # frames read between two checks of the actions

    def __init__(self, first, actions, lost_id=None, boot_id=None):
        super().__init__(daemon=True)
        self.actions = list(actions)
        self.lost_id = lost_id
        self.boot_id = boot_id
        self.lost = 0  # cycles whose lost_id frame never came (after its SYNC)
        self.boots = 0  # boot-up heartbeats (data 00) of boot_id
        self.sync_open = False  # a SYNC seen, its lost_id frame not yet
        self.counter = None  # the newest SYNC counter read
        # The next action's delay and what it counts from: (SYNC counter, lost, boots).
        self.next_at = first
        self.base = (0, 0, 0)
        self.log = []
        self.stop = False
        self.s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
        ids = [0x080] + [i for i in (lost_id, boot_id) if i is not None]
        self.s.setsockopt(socket.SOL_CAN_RAW, socket.CAN_RAW_FILTER,
                          b"".join(struct.pack("=II", i, 0x7FF) for i in ids))
        self.s.setblocking(False)
        self.s.bind(("vcan0",))

    def read_batch(self):
        """Up to BATCH queued frames, in order (the lost count needs the order)."""
        for _ in range(self.BATCH):
            try:
                frame = self.s.recv(16)
            except BlockingIOError:
                return
            except OSError:  # ENETDOWN, once, after `ip link set vcan0 down`
                return
            can_id = struct.unpack_from("<I", frame, 0)[0] & 0x7FF
            if can_id == 0x080:
                if self.sync_open and self.lost_id is not None:
                    self.lost += 1
                self.sync_open = True
                self.counter = struct.unpack_from("<I", frame, 8)[0]
            elif can_id == self.boot_id:
                if frame[4] >= 1 and frame[8] == 0x00:
                    self.boots += 1
            else:
                self.sync_open = False

    def run(self):
        while not self.stop and self.actions:
            if not select.select([self.s], [], [], 0.2)[0]:
                continue
            self.read_batch()
            if self.counter is None:
                continue
            mode = self.actions[0][3] if len(self.actions[0]) > 3 else "sync"
            since = {"lost": self.lost - self.base[1], "boot": self.boots - self.base[2]}.get(
                mode, self.counter - self.base[0])
            if since >= self.next_at:
                _, name, fn = self.actions.pop(0)[:3]
                fn()
                self.log.append({"action": name, "at_sync": self.counter, "lost": self.lost,
                                 "t": time.time()})
                self.base = (self.counter, self.lost, self.boots)
                self.next_at = self.actions[0][0] if self.actions else None


def error_frame(cls):
    """A SocketCAN error frame of class `cls` (CAN_ERR_BUSOFF 0x40, CAN_ERR_RESTARTED
    0x100) on vcan0: what a CAN controller's driver reports; vcan has no
    controller, so the bus-off is emulated by its error frames."""
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind(("vcan0",))
    s.send(struct.pack("=IB3x8s", 0x20000000 | cls, 8, bytes(8)))
    s.close()


def nmt(cmd, node):
    s = socket.socket(socket.AF_CAN, socket.SOCK_RAW, socket.CAN_RAW)
    s.bind(("vcan0",))
    s.send(struct.pack("=IB3x8s", 0x000, 2, bytes([cmd, node]) + bytes(6)))
    s.close()


def inner(plan_path):
    plan = json.load(open(plan_path))
    for row in plan["rows"]:
        name, kind, arg = row["name"], row["kind"], row["arg"]
        d = os.path.join(plan["out"], name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        sh("tc qdisc del dev vcan0 root 2>/dev/null")
        ok = True
        if kind == "netem":
            # netem on a running bench: from SYNC 20 (the master's start
            # sequence is over; a frame lost in it halts the arm: a start
            # timeout, not what the row measures). A no-op qdisc first, so
            # that the change is one `tc qdisc change`.
            ok = sh("tc qdisc add dev vcan0 root netem delay 0ms").returncode == 0
        if kind == "window":
            # The filter is in place before the run, into a band whose netem
            # loses nothing yet: at the SYNC counter only one `tc qdisc change`
            # runs (adding the filter then took seconds inside UML: em_canid's
            # module load, and the window began hundreds of cycles late).
            # More ids after the window's (e.g. the joint's EMCY) share its band.
            cid = int(arg.split()[0], 16)
            match = " or ".join(f"canid(sff 0x{int(i, 16):x})" for i in [arg.split()[0]] + arg.split()[3:])
            ok = sh("tc qdisc add dev vcan0 root handle 1: prio && "
                    "tc qdisc add dev vcan0 parent 1:3 handle 30: netem loss 0% && "
                    f"tc filter add dev vcan0 parent 1:0 prio 1 basic match '{match}' "
                    "flowid 1:3").returncode == 0
        last_on = None
        if kind == "last":
            # The run's very last SYNC (its counter's four bytes), or joint 2's
            # COMMAND answering it (its Cycle byte, data[2]; the same byte 256
            # cycles earlier is passed: the loss goes on 200 SYNCs before the
            # end). em_cmp's offsets count from the CAN frame: data at 8.
            last = int(round(plan["duration"] * 1000)) - 1
            if arg == "sync":
                match = "canid(sff 0x080)" + "".join(
                    f" and cmp(u8 at {8 + i} layer link eq {(last >> 8 * i) & 0xFF})" for i in range(4))
            else:
                match = f"canid(sff 0x202) and cmp(u8 at 10 layer link eq {last & 0xFF})"
                last_on = max(0, last - 200) if last >= 256 else None
            ok = sh("tc qdisc add dev vcan0 root handle 1: prio && "
                    "tc qdisc add dev vcan0 parent 1:3 handle 30: netem loss "
                    f"{'0' if last_on is not None else '100'}% && "
                    f"tc filter add dev vcan0 parent 1:0 prio 1 basic match '{match}' "
                    "flowid 1:3").returncode == 0
        if not ok:
            json.dump({"error": f"tc failed for {kind} {arg}"}, open(os.path.join(d, "inner.json"), "w"))
            continue
        rec = subprocess.Popen([plan["build"] + "/mrm-trace", "record", "--can", "vcan0", "--out",
                                d + "/bus.log"], stderr=open(d + "/record.log", "w"))
        for _ in range(500):
            if os.path.exists(d + "/bus.log.tmp"):
                break
            time.sleep(0.02)
        extra, watch, tc = [], None, None
        if kind in ("babble", "babble0"):
            def babble_on():
                extra.append(subprocess.Popen(["cangen", "vcan0"] + arg.split(),
                                              stderr=subprocess.DEVNULL))

            def babble_off():
                for p in extra:
                    p.terminate()
                    p.wait()
            if kind == "babble":
                # From SYNC 50 (the master's start sequence is over) for 200 cycles.
                watch = SyncWatch(50, [(0, "cangen on", babble_on), (200, "cangen off", babble_off)])
            else:
                # From before the first SYNC: through the joints' boot-up and the
                # master's NMT start sequence, until SYNC 200.
                babble_on()
                watch = SyncWatch(200, [(0, "cangen off", babble_off)])
            watch.start()
        if kind == "netem":
            tc = TcBatch()
            watch = SyncWatch(20, [(0, "netem " + arg, lambda: tc(f"qdisc change dev vcan0 root netem {arg}"))])
            watch.start()
        if kind == "window":
            start, n = int(arg.split()[1]), int(arg.split()[2])
            band = "qdisc change dev vcan0 parent 1:3 handle 30: netem loss "
            tc = TcBatch()
            watch = SyncWatch(start, [
                (0, "loss on", lambda: tc(band + "100%")),
                (n, "loss off", lambda: tc(band + "0%"), "lost"),  # n frames really lost
                # Recovery through NMT, as docs/safety.md documents: reset-node clears
                # the latched fault, then start every node.
                (100, "nmt reset 1", lambda: nmt(0x81, 1)),
                (1, "nmt start all", lambda: nmt(0x01, 0), "boot"),  # once node 1 is back
            ], lost_id=cid, boot_id=0x701)
            watch.start()
        if last_on is not None:
            tc = TcBatch()
            watch = SyncWatch(last_on, [(0, "loss on", lambda: tc(
                "qdisc change dev vcan0 parent 1:3 handle 30: netem loss 100%"))])
            watch.start()
        if kind == "linkdown":
            # The interface down for `arg` seconds at SYNC 300 (every sender's
            # send fails ENETDOWN, every socket reads it once), then up. No NMT:
            # nothing latches (a reset-node of a running joint reads to the
            # master as a reboot and halts the arm).
            watch = SyncWatch(300, [(0, "link down/up", lambda: sh(
                f"ip link set vcan0 down; sleep {arg}; ip link set vcan0 up"))])
            watch.start()
        if kind == "busoff":
            # Bus-off for `arg` SYNCs from SYNC 300, as the driver says it
            # (error frames: CAN_ERR_BUSOFF, then CAN_ERR_RESTARTED), then NMT.
            watch = SyncWatch(300, [
                (0, "bus-off", lambda: error_frame(0x40)),
                (int(arg), "restarted", lambda: error_frame(0x100)),
                (100, "nmt reset all", lambda: nmt(0x81, 0)),
                (1, "nmt start all", lambda: nmt(0x01, 0), "boot"),
            ], boot_id=0x701)
            watch.start()
        sim_extra = []
        if kind == "amp":
            # mrm-sim corrupts what its amplifier takes; no joint faults, no NMT.
            sim_extra = ["--sim-args", arg]
        if kind == "sim":
            # mrm-sim makes the fault at its own SYNC counters, exactly; the
            # watch only marks the window and sends the recovery's NMT.
            sim_extra = ["--sim-args", arg]
            start = int(re.search(r"--inject-from (\d+)", arg).group(1))
            n = int(re.search(r"--inject-cycles (\d+)", arg).group(1))
            watch = SyncWatch(start, [
                (0, "injection on", lambda: None), (n, "injection off", lambda: None),
                (100, "nmt reset 1", lambda: nmt(0x81, 1)),
                (1, "nmt start all", lambda: nmt(0x01, 0), "boot"),  # once node 1 is back
            ], boot_id=0x701)
            watch.start()
        t0 = time.time()
        env = dict(os.environ, MRM_LAB_CANDUMP="0")
        lab = subprocess.run([plan["build"] + "/mrm-lab", "run", "--config", plan["config"],
                              "--situation", plan["situation"], "--controller", "adrc",
                              "--duration", str(plan["duration"]), "--bus", "vcan0", "--out", d,
                              "--quiet"] + sim_extra, env=env, stdout=open(d + "/lab.txt", "w"),
                             stderr=subprocess.STDOUT)
        wall = time.time() - t0
        for p in extra:
            p.terminate()
            p.wait()
        if watch:
            watch.stop = True
            watch.join(2)
        if tc:
            tc.close()
        sh("tc qdisc del dev vcan0 root 2>/dev/null")
        rec.send_signal(2)
        rec.wait(30)
        json.dump({"rc": lab.returncode, "wall_s": wall, "actions": watch.log if watch else []},
                  open(os.path.join(d, "inner.json"), "w"))
        print(f"fault-matrix: {name}: mrm-lab exit {lab.returncode}, {wall:.0f} s", flush=True)
