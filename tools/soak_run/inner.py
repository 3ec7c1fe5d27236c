# SPDX-License-Identifier: Apache-2.0
"""tools/soak, inside tools/with-vcan: the arm's processes, their restarts on
the schedule, the resident-memory samples, the SYNC log and cyclictest.

Recovery after every scheduled restart (the only one the tree has: the master
resets no node by itself, and a node that reboots mid-run halts the arm):
  1. mrm-master gets SIGTERM: it sends NMT pre-operational to every node (the
     amplifiers hear torque off) and writes its stats; no SYNC follows, so no
     process counts a cycle while the arm is down;
  2. the process due (a joint or mrm-sim) gets SIGTERM, writes its stats, and a
     fresh one starts (mrm-sim: "modules ready"; the plant starts again at the
     situation's initial state: the arm is re-homed);
  3. a new mrm-master starts and, once its socket is bound, one NMT reset-node
     to every node: each joint clears its state and sends a boot-up heartbeat,
     the master boots and starts the nodes in order ("arm operational"), and
     the law resumes from SYNC 0 at the plant's current state.
Events: a line of JSON per happening in OUT/events.jsonl.
"""
import json
import os
import signal
import subprocess
import threading
import time

ROLES_ORDER = None  # set per plan: joint1..jointN, sim, master


class Arm:
    def __init__(self, plan):
        self.p = plan
        self.out = plan["out"]
        self.b = plan["build"]
        self.cfg = plan["config"]
        self.n = plan["joints"]
        self.procs = {}  # role -> (Popen, life index)
        self.lives = {}  # role -> lives started
        self.lock = threading.Lock()
        self.ev = open(os.path.join(self.out, "events.jsonl"), "a", buffering=1)
        self.t0 = time.monotonic()

    def event(self, kind, **kw):
        kw.update(t=round(time.monotonic() - self.t0, 3), kind=kind)
        self.ev.write(json.dumps(kw) + "\n")

    def life_dir(self, role):
        d = os.path.join(self.out, "lives", f"{role}.{self.lives.get(role, 0)}")
        os.makedirs(d, exist_ok=True)
        return d

    def start(self, role):
        with self.lock:
            self.lives[role] = self.lives.get(role, 0) + 1
        d = self.life_dir(role)
        stats = os.path.join(d, "stats.json")
        if role == "sim":
            cmd = [f"{self.b}/mrm-sim", "--modules-only", "--can", "vcan0", "--config", self.cfg,
                   "--situation", self.p["situation"], "--out", d, "--quiet", "--stats", stats,
                   "--duration", str(self.p["sim_duration_s"]), "--wait-master",
                   str(self.p["wait_master_s"])]
        elif role == "master":
            cmd = [f"{self.b}/mrm-master", "run", "--realtime", "--sync-period",
                   str(self.p["sync_period_s"]), "--can", "vcan0", "--config", self.cfg,
                   "--boot-timeout", "60", "--stats", stats]
        else:
            cmd = [f"{self.b}/mrm-joint", "--joint", role[len("joint"):], "--can", "vcan0",
                   "--config", self.cfg, "--situation", self.p["situation"], "--stats", stats]
        log = open(os.path.join(d, "log.txt"), "w")
        pr = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
        with self.lock:
            self.procs[role] = (pr, self.lives[role])
        self.event("start", role=role, life=self.lives[role], pid=pr.pid)
        return pr

    def stop(self, role, why):
        with self.lock:
            pr, life = self.procs.pop(role)
        pr.send_signal(signal.SIGTERM)
        try:
            rc = pr.wait(60)
        except subprocess.TimeoutExpired:
            pr.kill()
            rc = pr.wait()
            self.event("anomaly", role=role, life=life, what="did not stop within 60 s of SIGTERM")
        self.event("stop", role=role, life=life, rc=rc, why=why)
        return rc

    def alive_check(self):
        """A process that ended on its own is an anomaly (nothing here ends one
        but stop())."""
        with self.lock:
            dead = [(r, pr, life) for r, (pr, life) in self.procs.items() if pr.poll() is not None]
            for r, _, _ in dead:
                del self.procs[r]
        for r, pr, life in dead:
            self.event("anomaly", role=r, life=life, what=f"ended by itself, status {pr.returncode}")
        return not dead

    def log_of(self, role):
        return os.path.join(self.out, "lives", f"{role}.{self.lives[role]}", "log.txt")


def wait_for(pred, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if pred():
            return True
        time.sleep(0.1)  # poll: a file or /proc, until the condition holds
    return False


def can_receivers():
    n = 0
    for f in os.listdir("/proc/net/can"):
        if f.startswith("rcvlist_"):
            n += sum(1 for ln in open(f"/proc/net/can/{f}") if ln.rstrip().endswith(" raw"))
    return n


def has_line(path, text):
    try:
        return text in open(path).read()
    except OSError:
        return False


def start_ready(arm, role):
    arm.start(role)
    ready = "modules ready" if role == "sim" else "up on"
    if not wait_for(lambda: has_line(arm.log_of(role), ready), 60):
        arm.event("anomaly", role=role, what=f"no '{ready}' within 60 s")
        return False
    return True


def bring_up_master(arm, reset=True, then=None):
    """Step 3 of the recovery: a new master, NMT reset-node to all, operational.
    Not at the first start: joints that never saw a SYNC send a heartbeat every
    100 ms (runtime/lockstep_driver.cc) and the master boots them; a reset then
    would be a boot-up heartbeat in the middle of the start, a lost node."""
    before = can_receivers()
    arm.start("master")
    if not wait_for(lambda: can_receivers() > before, 30):
        arm.event("anomaly", role="master", what="its CAN socket was not bound within 30 s")
        return False
    r = subprocess.run([f"{arm.b}/mrm-master", "nmt", "reset", "--fd", "--can", "vcan0"],
                       capture_output=True, text=True) if reset else None
    if r is not None:
        arm.event("nmt_reset", rc=r.returncode)
    if r is not None and r.returncode != 0:
        arm.event("anomaly", what=f"mrm-master nmt reset: status {r.returncode} {r.stderr.strip()}")
        return False
    if then and not start_ready(arm, then):
        return False
    t = time.monotonic()
    if not wait_for(lambda: has_line(arm.log_of("master"), "arm operational"), 120):
        arm.event("anomaly", role="master", what="arm not operational within 120 s of the reset")
        return False
    arm.event("operational", after_s=round(time.monotonic() - t, 2))
    return True


def sampler(arm, stop):
    """Resident memory (VmRSS, /proc) of every process of the arm, every period."""
    f = open(os.path.join(arm.out, "rss.csv"), "w", buffering=1)
    f.write("t_s,role,life,pid,rss_kib\n")
    while not stop.wait(arm.p["sample_s"]):
        with arm.lock:
            items = [(r, pr.pid, life) for r, (pr, life) in arm.procs.items()]
        t = round(time.monotonic() - arm.t0, 1)
        for r, pid, life in items:
            try:
                for ln in open(f"/proc/{pid}/status"):
                    if ln.startswith("VmRSS:"):
                        f.write(f"{t},{r},{life},{pid},{ln.split()[1]}\n")
            except OSError:
                pass  # it ended between the listing and the read: alive_check says so


def inner(plan_path):
    plan = json.load(open(plan_path))
    arm = Arm(plan)
    out = plan["out"]
    roles = plan["restart_order"]
    # The SYNC frames only (id 0x080), with the kernel's receive timestamps:
    # their gaps are the jitter; SCHED_FIFO so the observer is not the one
    # that waits (the VM runs this as root).
    before = can_receivers()
    dump = subprocess.Popen(["chrt", "-f", "10", "candump", "-d", "-r", "4194304", "-L",
                             "vcan0,080:7FF"],
                            stdout=open(os.path.join(out, "sync.log"), "w"),
                            stderr=open(os.path.join(out, "candump.err"), "w"))
    if not wait_for(lambda: can_receivers() > before, 30):
        arm.event("anomaly", what="candump's socket was not bound within 30 s")
    # The platform's own figure: one periodic thread at the SYNC period.
    ct = None
    if plan["cyclictest"]:
        ct = subprocess.Popen(["cyclictest", "-t1", "-q", "-m", "-i",
                               str(int(plan["sync_period_s"] * 1e6)), "-D",
                               f"{int(plan['duration_s'])}s", "-h", str(plan["hist_us"]),
                               f"--histfile={out}/cyclictest_hist.txt"],
                              stdout=open(os.path.join(out, "cyclictest.txt"), "w"),
                              stderr=subprocess.STDOUT)
    stop = threading.Event()
    th = threading.Thread(target=sampler, args=(arm, stop), daemon=True)
    th.start()
    arm.start("sim")
    ok = wait_for(lambda: has_line(arm.log_of("sim"), "modules ready"), 60)
    for j in range(1, plan["joints"] + 1):
        arm.start(f"joint{j}")
    ok = ok and wait_for(lambda: all(has_line(arm.log_of(f"joint{j}"), "up on")
                                     for j in range(1, plan["joints"] + 1)), 60)
    ok = ok and bring_up_master(arm, reset=False)
    end = arm.t0 + plan["duration_s"]
    next_restart = time.monotonic() + plan["restart_every_s"] if plan["restart_every_s"] else None
    k = 0
    while ok and time.monotonic() < end:
        time.sleep(1)  # the schedule's tick: a process ending, a restart due, the end
        if not arm.alive_check():
            ok = False
            break
        if next_restart and time.monotonic() >= next_restart and time.monotonic() < end - 20:
            victim = roles[k % len(roles)]
            k += 1
            arm.event("restart", role=victim)
            arm.stop("master", "restart")
            if victim != "master":
                arm.stop(victim, "restart")
            if victim == "sim":
                ok = start_ready(arm, "sim")
            # A fresh joint starts after the reset: its boot-up heartbeat then
            # comes while the master waits for boot-ups, never after the
            # master has seen every node (its idle heartbeat before the
            # others' boot-ups was a "reboot during operation", a lost node).
            ok = ok and bring_up_master(arm, then=victim if victim.startswith("joint") else None)
            next_restart += plan["restart_every_s"]
    # The end: the master first (the arm goes pre-operational), then the rest.
    for r in ["master", "sim"] + [f"joint{j}" for j in range(1, plan["joints"] + 1)]:
        if r in arm.procs:
            arm.stop(r, "end")
    stop.set()
    th.join()
    if ct:
        try:
            ct.wait(30)
        except subprocess.TimeoutExpired:
            ct.send_signal(signal.SIGINT)
            ct.wait(30)
    dump.send_signal(signal.SIGTERM)
    dump.wait(30)
    arm.event("end", ok=ok)
    return 0 if ok else 1
