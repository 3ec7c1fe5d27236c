#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Safety fault tests of the real processes on vcan0 (run under tools/with-vcan).

  hil_faults.py --build DIR --case CASE [--keep DIR]

Each case starts candump, the joints (mrm-joint) and the simulator (mrm-sim),
makes a fault happen, and asserts states (the joints' --stats JSON), frames
(candump: EMCY, COMMAND, heartbeats) and times. Exit 0 = pass, 1 = fail.
Cases: sim_stop_lockstep, sim_stop_realtime, joint_kill_restart,
inject_crc_2, inject_crc_3, inject_stale_2, inject_stale_3.
"""
import argparse, csv, json, os, re, shutil, signal, subprocess, sys, tempfile, time

SRC = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
CONFIG = os.path.join(SRC, "config", "bench_2joint.yaml")
PERIOD_S = 0.001
FAILS = []


def can_receivers():
    """Raw CAN sockets bound in this kernel (/proc/net/can's receive lists):
    a new one is a candump (or a joint) that will see every frame from now on."""
    n = 0
    for name in ("rcvlist_all", "rcvlist_fil", "rcvlist_inv", "rcvlist_sff", "rcvlist_eff"):
        try:
            with open(f"/proc/net/can/{name}") as f:
                n += sum(1 for line in f if line.rstrip().endswith(" raw"))
        except FileNotFoundError:
            pass
    return n


def check(cond, what):
    print(("  ok   " if cond else "  FAIL ") + what, flush=True)
    if not cond:
        FAILS.append(what)


class Bench:
    def __init__(self, build, work, config=CONFIG):
        self.build, self.work, self.config = build, work, config
        self.procs = {}
        self.candump_stopped = False
        # Line-buffered, so that waiting for a frame sees it when it is on the bus.
        stdbuf = ["stdbuf", "-oL"] if shutil.which("stdbuf") else []
        # -r 4 MiB: real-time joints flood the bus with local-tick COMMANDs, and a
        # candump with the default buffer, descheduled in a loaded UML, lost ~40 %
        # of a run's frames, the EMCYs among them. -d: a drop is a DROPCOUNT line,
        # never silent (frames() fails on it).
        # The live log is on the VM's own tmpfs (/dev/shm) and copied into the
        # work folder once candump has stopped. The work folder is the host's
        # (hostfs): a line-buffered candump made one host write per frame there,
        # each one stopping the whole VM's kernel for its duration, and against
        # real-time joints' frames it fell behind its 4 MiB buffer and dropped
        # (the clean-clone CI of 2026-12-18, sim_stop_realtime, idle host: 10723
        # frames dropped; 1 of 2 runs by hand).
        shm = "/dev/shm" if os.access("/dev/shm", os.W_OK) else None
        fd, self.dump_log = tempfile.mkstemp(prefix="candump.", suffix=".log", dir=shm)
        # SCHED_FIFO (the VM runs the tests as root): the joints are ordinary
        # tasks, and real-time ones busy the VM's one CPU every period; the
        # observer must not be the one that waits.
        fifo = ["chrt", "-f", "10"] if shutil.which("chrt") else []
        bound_before = can_receivers()
        self.candump = subprocess.Popen(fifo + stdbuf + ["candump", "-d", "-r", "4194304", "-L",
                                                         "vcan0"],
                                        stdout=os.fdopen(fd, "w"), stderr=subprocess.DEVNULL)
        # Nothing goes on the bus before candump's socket is bound.
        t0 = time.time()
        while can_receivers() <= bound_before and self.candump.poll() is None:
            if time.time() - t0 > 30:
                break
            time.sleep(0.02)  # poll: the kernel's receive list, until candump is in it
        check(can_receivers() > bound_before, "candump bound its socket on vcan0")

    def path(self, name):
        return os.path.join(self.work, name)

    def joint(self, n, mode="--lockstep", tag=""):
        name = f"j{n}{tag}"
        cmd = [os.path.join(self.build, "mrm-joint"), "--joint", str(n), "--config", self.config,
               mode, "--stats", self.path(name + ".json"), "--log", self.path(name + ".csv")]
        self.procs[name] = subprocess.Popen(cmd, stderr=open(self.path(name + ".err"), "w"))
        return name

    def sim(self, *args, duration=60):
        cmd = [os.path.join(self.build, "mrm-sim"), "--config", self.config, "--quiet",
               "--duration", str(duration), "--out", self.work, "--csv-name", "sim.csv",
               "--stats", self.path("sim.json")] + list(args)
        self.procs["sim"] = subprocess.Popen(cmd, stderr=open(self.path("sim.err"), "w"))

    def signal(self, name, sig):
        self.procs[name].send_signal(sig)

    def wait(self, name, timeout=20):
        try:
            return self.procs[name].wait(timeout)
        except subprocess.TimeoutExpired:
            self.procs[name].kill()
            return self.procs[name].wait()

    def stop_all(self):
        for name, p in self.procs.items():
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for name in self.procs:
            self.wait(name)
        self.stop_candump()

    # Sent once every process has stopped: candump has logged the whole run
    # when it has logged this. In a loaded UML candump lags the bus by hundreds
    # of cycles (its 4 MiB buffer holds them); stopping it a fixed 0.2 s after
    # the run lost that tail (joint_kill_restart: the restart's boot-up and
    # enabled commands, campaign of 2026-12-18). Not a protocol id (nodes <= 16).
    END_MARK = "7FF#E0D0F1A5"

    def stop_candump(self, timeout=120):
        if self.candump_stopped:
            return
        self.candump_stopped = True
        rc = self.candump.poll()
        if rc is not None:  # killed or failed mid-run: its log is not the whole run
            self.keep_candump_log()  # what it did log is the evidence
            check(False, f"candump exited during the run (status {rc}): the log is incomplete")
            return
        sent = subprocess.run(["cansend", "vcan0", self.END_MARK], capture_output=True, text=True)
        check(sent.returncode == 0, f"cansend vcan0 {self.END_MARK} (the log's end marker): "
                                    f"status {sent.returncode} {sent.stderr.strip()}")
        mark, logged, t0 = " " + self.END_MARK, False, time.time()
        with open(self.dump_log) as f:
            tail = ""
            while sent.returncode == 0 and not logged and time.time() - t0 < timeout:
                tail = tail[-64:] + f.read()
                logged = mark in tail
                if not logged:
                    time.sleep(0.2)  # poll: candump's log, until the end marker is in it
        self.candump.send_signal(signal.SIGINT)
        self.candump.wait(5)
        self.keep_candump_log()
        check(logged, f"candump logged the whole run (its end marker within {timeout} s: "
                      f"{time.time() - t0:.1f} s)")

    def keep_candump_log(self):
        """The live log into the case's folder (read from there from now on); the
        temporary file goes, so a host fallback (/dev/shm not writable) leaves none."""
        kept = self.path("candump.log")
        shutil.copyfile(self.dump_log, kept)
        os.remove(self.dump_log)
        self.dump_log = kept

    def frames(self, drop_check=True):
        """[(t, id, bytes)] from candump -L (so far, while it runs); a frame candump
        dropped fails the case."""
        out, drops = [], []
        for line in open(self.dump_log):
            m = re.match(r"\((\d+\.\d+)\) \S+ ([0-9A-Fa-f]+)#([0-9A-Fa-f]*)", line)
            if m and m.group(2).upper() != "7FF":
                out.append((float(m.group(1)), int(m.group(2), 16), bytes.fromhex(m.group(3))))
            elif line.startswith("DROPCOUNT"):
                drops.append(line.strip())
        if drop_check:
            check(not drops, "candump dropped no frame" + (f" ({drops[-1]})" if drops else ""))
        return out

    def wait_log(self, pred, timeout):
        """Until pred(frames logged so far) holds: for an event in bus order, which a
        count of frames so far (candump lagging the bus) cannot tell."""
        t0 = time.time()
        while time.time() - t0 < timeout:
            if pred(self.frames(drop_check=False)):
                return True
            time.sleep(0.3)  # poll: candump's log, until the event is in it
        return False

    def wait_said(self, name, text, timeout):
        """Until process `name`'s stderr has a line starting with text (e.g. mrm-joint's
        "up on": its socket is bound and its boot-up heartbeat is out)."""
        t0 = time.time()
        while time.time() - t0 < timeout:
            with open(self.path(name + ".err")) as f:
                if any(line.startswith(text) for line in f):
                    return True
            if self.procs[name].poll() is not None:
                return False
            time.sleep(0.1)  # poll: the process's stderr, until it says the line
        return False

    def joints_up(self, joints):
        """Waits until each joint says it is up (socket bound, boot-up sent): the
        simulator starts only then."""
        for n in joints:
            check(self.wait_said(f"j{n}", f"mrm-joint {n}: up on", 30), f"joint {n} is up")

    def stats(self, name):
        with open(self.path(name + ".json")) as f:
            return json.load(f)

    def count(self, fid):
        """Frames with this id so far (candump is line-buffered through a file: approximate)."""
        n = 0
        try:
            with open(self.dump_log) as f:
                for line in f:
                    if f" {fid:03X}#" in line:
                        n += 1
        except FileNotFoundError:
            pass
        return n

    def wait_frames(self, fid, n, timeout):
        t0 = time.time()
        while time.time() - t0 < timeout:
            if self.count(fid) >= n:
                return True
            time.sleep(0.2)  # poll: candump's log, until it holds n frames
        return False


def command(data):
    """(torque counts, enable) of a COMMAND payload."""
    return int.from_bytes(data[0:2], "little", signed=True), bool(data[3] & 0x10)


def emcy(data):
    return {"code": int.from_bytes(data[0:2], "little"), "register": data[2], "fault": data[3],
            "cycle": data[4], "detail": int.from_bytes(data[5:8], "little")}


def first_emcy(frames, node):
    """(time, fields) of the node's first EMCY on the bus, checked present; None if not."""
    em = [(t, emcy(d)) for (t, i, d) in frames if i == 0x080 + node]
    check(len(em) >= 1, f"EMCY 0x{0x80 + node:03X} on the bus")
    return em[0] if em else None


def commands_after(frames, node, t):
    return [command(d) for (ft, i, d) in frames if i == 0x200 + node and ft > t]


def write_config(work, overrides):
    """A copy of the bench files with some keys replaced ({key: value})."""
    for name in ("bench_2joint.yaml", "conditions.yaml", "situations.yaml"):
        shutil.copy(os.path.join(SRC, "config", name), work)
    path = os.path.join(work, "bench_2joint.yaml")
    text = open(path).read()
    for key, value in overrides.items():
        text, n = re.subn(rf"^(\s*){key}: *[^\s#]+", rf"\g<1>{key}: {value}", text, flags=re.M)
        assert n == 1, f"{key} not in {path}"
    open(path, "w").write(text)
    return path


def config_value(path, key):
    m = re.search(rf"^\s*{key}: *([^\s#]+)", open(path).read(), flags=re.M)
    return float(m.group(1))


# ---- cases --------------------------------------------------------------------

def run_then_kill_sim(b, joint_mode, emcy_wait_s):
    """Both joints (in joint_mode), the simulator in the same mode for 500
    cycles, then SIGKILL; waits for each joint's EMCY (the event, not a fixed
    time a loaded host may overrun), then stops everything."""
    for n in (1, 2):
        b.joint(n, joint_mode)
    b.joints_up((1, 2))
    b.sim(joint_mode)
    check(b.wait_frames(0x080, 500, 60), "the simulator ran 500 cycles")
    b.signal("sim", signal.SIGKILL)
    b.wait("sim")
    for n in (1, 2):
        b.wait_frames(0x080 + n, 1, emcy_wait_s)

    # The cases check the joints' COMMANDs after their EMCY: stop once the
    # log holds one for each joint (in bus order).
    def command_after_emcy(fr, n):
        em = next((k for k, (t, i, d) in enumerate(fr) if i == 0x080 + n), None)
        return em is not None and any(i == 0x200 + n for (t, i, d) in fr[em + 1:])

    b.wait_log(lambda fr: all(command_after_emcy(fr, n) for n in (1, 2)), 60)
    b.stop_all()


def sim_stop_lockstep(b):
    """Lock-step: the simulator dies (SIGKILL) -> SYNC lost on every joint after
    the bench's sync_timeout_s: EMCY 0x8100, zero torque, fault in the stats."""
    timeout_s = config_value(b.config, "sync_timeout_s")
    run_then_kill_sim(b, "--lockstep", timeout_s + 60)
    fr = b.frames()
    t_last_sync = max(t for (t, i, d) in fr if i == 0x080)
    for n in (1, 2):
        s = b.stats(f"j{n}")
        check(s["fault"] == "sync_lost" and s["drive_state"] == "fault",
              f"joint {n}: stats fault={s['fault']} state={s['drive_state']} (sync_lost, fault)")
        check(any(command(d)[1] for (t, i, d) in fr if i == 0x200 + n),
              f"joint {n} was operational (enabled commands) before")
        em = first_emcy(fr, n)
        if not em:
            continue
        t, e = em
        check(e["code"] == 0x8100 and e["fault"] == 6 and e["register"] == 0x11,
              f"joint {n}: EMCY code 0x{e['code']:04X} fault {e['fault']} reg 0x{e['register']:02X} "
              "(0x8100, 6 sync_lost, 0x11)")
        dt = t - t_last_sync
        check(timeout_s - 0.01 <= dt <= timeout_s + 1.0,
              f"joint {n}: EMCY {dt * 1e3:.0f} ms after the last SYNC (sync_timeout "
              f"{timeout_s * 1e3:.0f} ms, UML slack 1000 ms)")
        after = commands_after(fr, n, t - 1e-6)
        check(len(after) >= 1 and all(c == (0, False) for c in after),
              f"joint {n}: {len(after)} COMMAND frames after the EMCY, all zero torque, amplifier off")


def sim_stop_realtime(b, n_fault=5000):
    """Real-time joints (own 1 kHz clock): the simulator dies -> no SYNC, the
    joints tick on their own clock on held data -> sensor timeout in the N-th
    period of the joint's clock without a fresh sample (periods its loop
    skipped count too; JointModule::hrt_supervise_period), EMCY 0x8130, zero
    torque. The simulator runs
    --realtime too, so that SYNC keeps coming on its own clock whatever the
    joints do: a lock-step simulator, waiting for the joints' answers and
    flooded by their local-tick COMMAND frames, was seen silent for 1-8 s
    before the kill under load, and a joint faults on that silence, rightly.
    Inside UML (100 Hz timer) the simulator skips ahead to the period it
    wakes in (SYNC every ~10 ms; the longest silence at load 4 was 0.6 s)
    and the joints' loops skip ~9 of every 10 periods, so N = 5000 here:
    5 s, 8x that silence. The fault must come after the kill, and before
    the SYNC timeout (20 s in this bench copy)."""
    run_then_kill_sim(b, "--realtime", 60)
    fr = b.frames()
    for n in (1, 2):
        s = b.stats(f"j{n}")
        check(s["fault"] == "sensor_timeout" and s["drive_state"] == "fault",
              f"joint {n}: stats fault={s['fault']} state={s['drive_state']} (sensor_timeout, fault)")
        check(s.get("mode") == "realtime" and s["timing"]["cycles"] > 500,
              f"joint {n}: real-time loop ran {s['timing']['cycles']} cycles, wake-up p99 "
              f"{s['timing']['wake_us']['p99']} us max {s['timing']['wake_us']['max']:.0f} us "
              f"(UML), overruns {s['timing']['overruns']}, periods skipped "
              f"{s['timing']['missed_cycles']}")
        # Periods of the joint's clock (run or skipped) from the last fresh
        # sample to the fault, from the joint's telemetry: a row per cycle run,
        # with the loop's period index; a fresh run leaves held_cycles as it was.
        rows = list(csv.DictReader(open(b.path(f"j{n}.csv"))))
        fault_i = next((i for i, r in enumerate(rows) if int(r["fault"]) != 0), None)
        check(fault_i is not None and fault_i >= 2, f"joint {n}: telemetry shows the fault")
        if fault_i is None or fault_i < 2:
            continue
        last_fresh = max(i for i in range(1, fault_i + 1)
                         if rows[i]["held_cycles"] == rows[i - 1]["held_cycles"])
        loop = lambda i: int(rows[i]["loop_cycle"]) - int(rows[last_fresh]["loop_cycle"])
        held = int(rows[fault_i]["held_cycles"]) - int(rows[last_fresh]["held_cycles"])
        check(held <= n_fault and loop(fault_i - 1) < n_fault <= loop(fault_i),
              f"joint {n}: no fault {loop(fault_i - 1)} periods after the last fresh sample, "
              f"fault at {loop(fault_i)} ({held} of them held cycles; N = {n_fault}: the first "
              f"period the joint ran after N)")
        em = first_emcy(fr, n)
        if not em:
            continue
        t, e = em
        syncs = [ft for (ft, i, d) in fr if i == 0x080]
        gap = max((y - x for (x, y) in zip(syncs, syncs[1:])), default=0.0)
        check(t > syncs[-1],
              f"joint {n}: the fault came after the simulator's last SYNC (longest SYNC silence "
              f"before it {gap:.3f} s; N periods = {n_fault * PERIOD_S:.1f} s)")
        check(e["code"] == 0x8130 and e["fault"] == 1 and n_fault <= e["detail"] <= loop(fault_i),
              f"joint {n}: EMCY code 0x{e['code']:04X} fault {e['fault']} detail {e['detail']} "
              f"(0x8130 lifeguard, 1 sensor_timeout, periods counted: {n_fault}..{loop(fault_i)})")
        t_sensor = max(ft for (ft, i, d) in fr if i == 0x180 + n and ft < t)
        # The claim is about cycles: count them on the bus. Every period the
        # joint runs after the last sample is one held cycle with its COMMAND;
        # periods its loop skipped count for the supervision too (so fewer
        # COMMAND frames). Wall time is UML's and only printed.
        cmds = sum(1 for (ft, i, d) in fr if i == 0x200 + n and t_sensor < ft < t)
        check(cmds <= n_fault,
              f"joint {n}: EMCY after {cmds} COMMAND frames (cycles) of the joint following the "
              f"last SENSOR frame on the bus (N = {n_fault}; "
              f"{(t - t_sensor) * 1e3:.1f} ms of UML wall time, "
              f"{s['timing']['missed_cycles']} periods skipped in the run)")
        after = commands_after(fr, n, t - 1e-6)
        check(len(after) >= 1 and all(c == (0, False) for c in after),
              f"joint {n}: {len(after)} COMMAND frames after the EMCY, all zero torque, amplifier off")


def joint_kill_restart(b):
    """Lock-step: SIGKILL joint 2 -> the simulated amplifier's watchdog zeroes
    its torque (watchdog_trips >= 1, tau2 == 0 in the CSV) while joint 1 keeps
    tracking; restart joint 2 -> pre-operational; NMT reset node 2 then start 2
    -> it rejoins (enabled commands, tau2 != 0 again). The bench copy has
    lockstep_timeout_s 0.1 (sensor_deadline_s 0.05): the simulator waits that
    long per cycle for the dead joint, so the watchdog (5 cycles) trips fast."""
    for n in (1, 2):
        b.joint(n)
    b.joints_up((1, 2))
    b.sim("--lockstep", duration=120)
    check(b.wait_frames(0x080, 500, 60), "the simulator ran 500 cycles")
    b.signal("j2", signal.SIGKILL)
    b.wait("j2")
    t_kill = time.time()

    # Waits in bus order, on the log: candump may lag the bus by hundreds of
    # cycles, so a count of frames logged so far says nothing about now.
    def syncs_after_last(fr, fid):
        last = max((k for k, (t, i, d) in enumerate(fr) if i == fid), default=-1)
        return sum(1 for (t, i, d) in fr[last + 1:] if i == 0x080)

    # Cycles, not seconds: lock-step waits 0.1 s per cycle for the dead joint;
    # 20 SYNC frames after joint 2's last COMMAND are 20 cycles without it, >>
    # the 5 of the watchdog.
    check(b.wait_log(lambda fr: syncs_after_last(fr, 0x202) >= 20, 120),
          "the simulator ran 20 cycles without joint 2")
    b.joint(2, tag="_restart")
    check(b.wait_said("j2_restart", "mrm-joint 2: up on", 30), "restarted joint 2 is up")
    # The joint takes its frames in bus order: the start follows the reset.
    subprocess.run(["cansend", "vcan0", "000#8102"], check=True)  # reset node 2
    subprocess.run(["cansend", "vcan0", "000#0102"], check=True)  # start node 2
    t_start = time.time()

    def commands_after_start(fr):
        start = max((k for k, (t, i, d) in enumerate(fr) if i == 0 and d == b"\x01\x02"),
                    default=None)
        return 0 if start is None else sum(1 for (t, i, d) in fr[start:] if i == 0x202)

    check(b.wait_log(lambda fr: commands_after_start(fr) >= 200, 120),
          "joint 2 answered 200 cycles after the NMT start")
    b.signal("sim", signal.SIGTERM)
    b.wait("sim")
    b.stop_all()
    sim = json.load(open(b.path("sim.json")))
    check(sim["watchdog_trips"] >= 1, f"sim: watchdog_trips = {sim['watchdog_trips']} (>= 1)")
    rows = list(csv.DictReader(open(b.path("sim.csv"))))
    tau2 = [float(r["tau2"]) for r in rows]
    # The outage: the longest run of tau2 == 0 after the joint was operational.
    first_on = next(i for i, v in enumerate(tau2) if v != 0.0)
    runs, i = [], first_on
    while i < len(tau2):
        if tau2[i] == 0.0:
            j = i
            while j < len(tau2) and tau2[j] == 0.0:
                j += 1
            runs.append((i, j))
            i = j
        else:
            i += 1
    check(len(runs) >= 1, "tau2 drops to 0 after the kill")
    if runs:
        a, z = max(runs, key=lambda r: r[1] - r[0])
        check(z - a >= 3, f"tau2 == 0 for {z - a} cycles (t {rows[a]['t']} .. {rows[z - 1]['t']} s)")
        e1 = max(abs(float(r["q1"]) - float(r["q_des1"])) for r in rows[a:z])
        tau1_on = all(float(r["tau1"]) != 0.0 for r in rows[a:z])
        check(tau1_on and e1 < 0.02,
              f"joint 1 keeps tracking meanwhile: tau1 != 0, max |e1| = {e1:.2e} rad (< 0.02)")
        check(z < len(tau2) and any(v != 0.0 for v in tau2[z:]),
              f"joint 2 rejoined: tau2 != 0 from t = {rows[z]['t'] if z < len(rows) else '-'} s on")
    s2 = b.stats("j2_restart")
    check(s2["fault"] == "none", f"restarted joint 2: fault={s2['fault']}")
    fr = b.frames()
    hb = [(t, d[0]) for (t, i, d) in fr if i == 0x702]
    check(any(v == 0 for (t, v) in hb) and any(v == 5 for (t, v) in hb if t > t_kill),
          "joint 2 heartbeats: boot-up (0) after the restart, operational (5) after NMT start")
    check(any(command(d)[1] for (t, i, d) in fr if i == 0x202 and t > t_start - 0.5),
          "joint 2 sends enabled commands after the NMT start")


def inject(b, kind, cycles, n_fault=3):
    """Lock-step: joint 1's sensor frames from cycle 2000 have a bad CRC or a
    stale alive counter for `cycles` cycles: fewer than N -> held and counted,
    no fault; N -> sensor_invalid fault, EMCY 0x8200."""
    for n in (1, 2):
        b.joint(n)
    b.joints_up((1, 2))
    b.sim("--inject-joint", "1", "--inject-from", "2000", "--inject-cycles", str(cycles),
          "--inject-kind", kind, duration=2.4)
    rc = b.wait("sim", timeout=120)
    check(rc == 0, f"the simulator finished 2400 cycles (rc {rc})")
    # Lock-step: the simulator's last cycle waited for both joints' answers;
    # stop the joints once the log holds them (in bus order).
    def answered_last_sync(fr):
        last = max((k for k, (t, i, d) in enumerate(fr) if i == 0x080), default=None)
        return last is not None and all(any(i == 0x200 + n for (t, i, d) in fr[last + 1:])
                                        for n in (1, 2))

    check(b.wait_log(answered_last_sync, 60), "both joints answered the last SYNC")
    b.stop_all()
    s1, s2 = b.stats("j1"), b.stats("j2")
    field = "bad_crc" if kind == "crc" else "stale"
    fr = b.frames()
    em1 = [emcy(d) for (t, i, d) in fr if i == 0x081]
    if cycles < n_fault:
        check(s1["fault"] == "none", f"joint 1: fault={s1['fault']} (none)")
        check(s1["held_cycles"] >= cycles and s1[field] == cycles,
              f"joint 1: held_cycles={s1['held_cycles']} (>= {cycles}), {field}={s1[field]} (== {cycles})")
        check(not any(e["fault"] != 0 for e in em1), f"no fault EMCY from joint 1 ({len(em1)} EMCY)")
    else:
        check(s1["fault"] == "sensor_invalid" and s1["drive_state"] == "fault",
              f"joint 1: fault={s1['fault']} state={s1['drive_state']} (sensor_invalid, fault)")
        check(s1[field] >= cycles, f"joint 1: {field}={s1[field]} (>= {cycles})")
        check(len(em1) >= 1, "EMCY 0x081 on the bus")
        if em1:
            e = em1[0]
            want_cycle = (2000 + n_fault - 1) & 0xFF
            check(e["code"] == 0x8200 and e["fault"] == 2 and e["detail"] == n_fault
                  and e["cycle"] == want_cycle,
                  f"joint 1: EMCY code 0x{e['code']:04X} fault {e['fault']} detail {e['detail']} "
                  f"cycle 0x{e['cycle']:02X} (0x8200, 2, {n_fault}, 0x{want_cycle:02X}: the Nth bad cycle)")
    check(s2["fault"] == "none" and s2[field] == 0, f"joint 2 untouched: fault={s2['fault']} {field}={s2[field]}")


CASES = {
    "sim_stop_lockstep": sim_stop_lockstep,
    "sim_stop_realtime": sim_stop_realtime,
    "joint_kill_restart": joint_kill_restart,
    "inject_crc_2": lambda b: inject(b, "crc", 2),
    "inject_crc_3": lambda b: inject(b, "crc", 3),
    "inject_stale_2": lambda b: inject(b, "stale", 2),
    "inject_stale_3": lambda b: inject(b, "stale", 3),
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--case", required=True, choices=sorted(CASES))
    ap.add_argument("--keep", help="keep the work folder here")
    a = ap.parse_args()
    work = a.keep or tempfile.mkdtemp(prefix=f"mrm_faults_{a.case}_")
    os.makedirs(work, exist_ok=True)
    config = CONFIG
    if a.case == "sim_stop_realtime":
        # N periods (5 s) must end before the SYNC timeout, or sync_lost comes first.
        config = write_config(work, {"sensor_fault_cycles": 5000, "sync_timeout_s": 20})
    elif a.case == "joint_kill_restart":
        config = write_config(work, {"lockstep_timeout_s": 0.1, "sensor_deadline_s": 0.05})
    print(f"case {a.case} (work {work})", flush=True)
    t0 = time.time()
    b = Bench(os.path.abspath(a.build), work, config)
    try:
        CASES[a.case](b)
    except Exception as e:  # a missing file or frame is a failure, with the reason
        check(False, f"{type(e).__name__}: {e}")
    finally:
        b.stop_all()
    print(f"case {a.case}: {'PASS' if not FAILS else 'FAIL'} in {time.time() - t0:.1f} s", flush=True)
    if FAILS:
        for name in sorted(os.listdir(work)):
            if name.endswith(".err"):
                print(f"--- {name}:\n" + open(os.path.join(work, name)).read()[-1500:])
    if not a.keep and not FAILS:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
