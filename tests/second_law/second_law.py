#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""A second implementation of the joint law, written from docs/control-law.md
alone ("Time and start", steps 0-9 and "The baseline"), checked against
the firmware's COMMAND frames in the golden traces (tests/data/*.log).

It replays each trace open loop: every SENSOR frame the firmware took is fed to
this law, and the torque it computes, quantised as firmware/protocol/PROTOCOL.md
("Quantization") says, is compared with the COMMAND the firmware sent for that
cycle. Frames are decoded from the byte tables of PROTOCOL.md (SYNC, SENSOR,
COMMAND, NMT), parameters read from the bench file, its conditions file and its
situations file (python3-yaml), and the reference from the situation's sums of
sines.

Tolerance: TOLERANCE_COUNTS COMMAND counts (2e-5 Nm each). Both laws run in
IEEE double, but the firmware's exp/pow/sincos are its own
(firmware/control/elementary.h) and a few sums are ordered differently, so the
two torques differ by ~1e-15 Nm; a difference that straddles a rounding
boundary of the 2e-5 Nm quantisation then reads as one count. Every state of
the law is driven by the measured frames (not by its own output), so such
differences do not grow. Two counts leaves room for one flip on each side and
still catches a documented detail done otherwise: `--sharpness` (ctest
second_law.sharpness) redoes a trace with each of MUTATIONS and requires each
to disagree beyond the tolerance (measured: 204 to 13631 counts).

Left out, because no golden trace exercises them (the script refuses a bench
that would need them): the elastic sensing (a module that declares
torque_sensor_stiffness_nm_per_rad > 0), coasting over missed samples
(hrt_coast: every golden cycle has its SENSOR), the yielding policy's
replaced torque, and identification mode. The friction-scale observer
(step 9) is implemented, but in these 1.2 s traces its estimate stays within
0.005 of 1, inside the band where the law applies 1: its effect on the command
is not checked here.

usage: second_law.py BENCH.yaml TRACE.log SITUATION CONTROLLER [--cycles N]
exit 0 agreement, 1 disagreement, 2 usage or input errors.
"""
import argparse
import math
import os
import re
import sys

try:
    import numpy as np
    import yaml
except ImportError as err:  # the configure checks these; a direct run says which
    print(f"second_law.py: {err}: install python3-numpy and python3-yaml "
          "(tools/setup-deps.sh)", file=sys.stderr)
    sys.exit(2)

TOLERANCE_COUNTS = 2
COMMAND_LSB_NM = 2e-5     # PROTOCOL.md, COMMAND MotorTorque
POSITION_LSB_RAD = 7.7e-6  # SENSOR Position
TORQUE_LSB_NM = 0.001      # SENSOR JointTorque


def fail(where, what, code=2):
    print(f"second_law.py: {where}: {what}", file=sys.stderr)
    sys.exit(code)


# ---- frames (PROTOCOL.md byte tables; little endian, two's complement) ----

def signed(value, bits):
    return value - (1 << bits) if value & (1 << (bits - 1)) else value


def read_frames(path):
    """candump -l lines: (time) iface ID#HEX -> [(id, bytes)]."""
    pat = re.compile(r"^\(\s*[0-9.]+\)\s+\S+\s+([0-9A-Fa-f]{3})#([0-9A-Fa-f]*)\s*$")
    frames = []
    try:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                m = pat.match(line)
                if not m:
                    fail(f"{path}:{n}", "not a candump -l line")
                frames.append((int(m.group(1), 16), bytes.fromhex(m.group(2))))
    except OSError as err:
        fail(path, err.strerror)
    return frames


def quantise(value, lsb, max_counts):
    """PROTOCOL.md: round half away from zero of one division, clamped."""
    x = value / lsb
    c = math.floor(abs(x) + 0.5) * (1 if x >= 0 else -1)
    return max(-max_counts, min(max_counts, c))


# ---- parameters (bench, conditions, situations) ----

def load_yaml(path):
    try:
        with open(path) as f:
            return yaml.safe_load(f)
    except OSError as err:
        fail(path, err.strerror)
    except yaml.YAMLError as err:
        fail(path, f"not YAML: {err}")


def number(text, where):
    """situations.yaml numbers may be written as pi, pi/20, 2*pi/3."""
    if isinstance(text, (int, float)):
        return float(text)
    s = str(text).replace(" ", "")
    if not re.fullmatch(r"[-+0-9.eE*/pi]+", s):
        fail(where, f"not a number: {text!r}")
    return float(eval(s, {"__builtins__": {}}, {"pi": math.pi}))  # checked above


class Sines:
    def __init__(self, terms, scale, where):
        self.terms = [(number(t["amplitude_rad"], where) * scale,
                       number(t["omega_rad_s"], where),
                       number(t.get("phase_rad", 0.0), where)) for t in terms]

    def at(self, t):
        q = qd = qdd = 0.0
        for a, w, ph in self.terms:
            s, c = math.sin(w * t + ph), math.cos(w * t + ph)
            q += a * s
            qd += a * w * c
            qdd -= a * w * w * s
        return q, qd, qdd


def joint_setup(bench_path, situation):
    try:
        return read_setup(bench_path, situation)
    except (KeyError, IndexError, TypeError, ValueError) as err:
        fail(bench_path, f"bench, conditions or situations file lacks or mistypes {err}")


def read_setup(bench_path, situation):
    bench = load_yaml(bench_path)
    here = os.path.dirname(os.path.abspath(bench_path))
    conds = load_yaml(os.path.join(here, bench["bench"]["conditions_file"]))
    sits = load_yaml(os.path.join(here, bench["bench"]["situations_file"]))
    if situation not in sits["situations"]:
        fail(bench_path, f"no situation '{situation}'")
    sit = sits["situations"][situation]
    row = conds["conditions"][sit["condition"]]
    joints = []
    for i, j in enumerate(bench["joints"]):
        p = dict(conds["common"])
        p.update(row)
        p.update(j["controller"])
        p["period_s"] = float(bench["bench"]["period_s"])
        p["rotor_inertia_kgm2"] = float(j["rotor_inertia_kgm2"])
        p["gear_ratio"] = float(j["gear_ratio"])
        if float(j.get("torque_sensor_stiffness_nm_per_rad", 0.0)) > 0.0:
            fail(bench_path, f"joints[{i}]: elastic sensing is not in the second law")
        for k in list(p):
            if k not in ("velocity_source", "stribeck_velocity"):
                p[k] = float(p[k])
        traj = Sines(sit["trajectories"][j["trajectory_of_joint"] - 1],
                     float(j["trajectory_scale"]), f"{situation}.trajectories")
        joints.append((p, traj))
    return joints


# ---- the law (docs/control-law.md) ----

def sat(x):
    return max(-1.0, min(1.0, x))


def lowpass_gain(fc, h):  # y += a (x - y), exact for a held input
    return 1.0 - math.exp(-2.0 * math.pi * fc * h)


class Law:
    """One joint. kind: adrc, baseline-sgn or baseline-sat."""

    def __init__(self, p, kind, mutation=None):
        self.p, self.kind, self.mut = p, kind, mutation
        self.h = p["period_s"]
        self.gamma = p["gear_ratio"]
        self.J = p["rotor_inertia_kgm2"] * p["gear_ratio"]
        self.b0 = 1.0 / self.J
        self.a_v = lowpass_gain(p["velocity_filter_hz"], self.h)
        self.a_t = lowpass_gain(p["torque_fb_lowpass_hz"], self.h)
        if mutation == "lowpass-euler":
            self.a_v = 2.0 * math.pi * p["velocity_filter_hz"] * self.h
            self.a_t = 2.0 * math.pi * p["torque_fb_lowpass_hz"] * self.h
        self.nominal = np.array([p["bf_hat_nms_per_rad"], p["fc_hat_nm"], p["fs_hat_nm"],
                                 p["ftau_hat_s2_per_rad2"]])
        self.bound = p["adapt_bound_frac"] * np.abs(self.nominal)
        self.r = p["tsm_q"] / p["tsm_p"]
        d, r = p["tsm_delta_rad"], self.r
        self.l1 = (2.0 - r) * d ** (r - 1.0)
        self.l2 = (r - 1.0) * d ** (r - 2.0)

    def start(self, q, tau_s, ref):
        """Initialisation: at the sample before the first step."""
        qd = ref[1]
        self.q_prev, self.v = q - qd * self.h, qd
        if self.mut == "velocity-start-at-rest":
            self.q_prev, self.v = q, 0.0
        self.x = np.array([q, qd, 0.0])
        self.theta = np.zeros(4)
        self.tau_prev = tau_s / self.gamma
        self.lp = self.tau_prev
        self.lam_hat = 1.0
        self.t = 0.0  # time since start

    def tsm(self, e):
        a = abs(e)
        if a > self.p["tsm_delta_rad"]:
            return math.copysign(a ** self.r, e), self.r * a ** (self.r - 1.0)
        return self.l1 * e + self.l2 * e * a, self.l1 + 2.0 * self.l2 * a

    def friction(self, v, w):
        p = self.p
        bf, fc, fs, ft = self.nominal
        sigma = sat(w / p["friction_v_eps_rad_s"])
        ex = math.exp(-ft * w * w)
        f = bf * v + (fc + fs * ex) * sigma
        Y = np.array([v, sigma, ex * sigma, -fs * w * w * ex * sigma])
        f_v = bf * v + (fc + fs * math.exp(-ft * v * v)) * sigma
        return f, Y, f_v

    def robust(self, Y, s):
        p = self.p
        u_u = -p["rho_f_nm"] * sat(s / p["eps_f_rad_s"])
        u_pv = np.array([-p["rho_n_nm"] * sat(y * s / p["eps_n"]) for y in Y])
        return u_u, float(Y @ (self.theta + u_pv))

    def limit_and_adapt(self, tau_c, Y, s):
        p = self.p
        tmax = p["tau_max_nm"]
        d = 1 if tau_c > tmax else (-1 if tau_c < -tmax else 0)
        tau_a = max(-tmax, min(tmax, tau_c))
        if abs(s) >= p["adapt_deadzone_rad_s"]:
            step = -self.h * p["adapt_gain"] * Y * s
            dc = float(Y @ step)
            if not ((d > 0 and dc > 0) or (d < 0 and dc < 0)):
                self.theta = np.clip(self.theta + step, -self.bound, self.bound)
        return tau_a

    def velocity(self, q):
        raw = (q - self.q_prev) / self.h
        self.q_prev = q
        self.v += self.a_v * (raw - self.v)
        return self.v

    def step(self, q, tau_s, ref):
        if self.kind == "adrc":
            return self.step_adrc(q, tau_s, ref)
        return self.step_baseline(q, tau_s, ref)

    def applied_scale(self):
        b = self.p["friction_scale_band"]
        d = self.lam_hat - 1.0
        if abs(d) <= b:
            return 1.0
        if abs(d) >= 2.0 * b:
            return self.lam_hat
        return 1.0 + d * (abs(d) - b) / b

    def step_adrc(self, q, tau_s, ref):
        p, h, b0 = self.p, self.h, self.b0
        qr, qdr, qddr = ref
        # 0. sensed torque; the last ESO step's input corrected
        tt = tau_s / self.gamma
        if self.mut != "no-sensor-sync":
            self.x[1] -= h * b0 * (tt - self.tau_prev)
        self.tau_prev = tt
        starting = self.t < p["torque_fb_start_s"] and self.mut != "no-start-rule"
        # 1. errors
        vf = self.velocity(q)
        v = self.x[1] if p["velocity_source"] == "eso_x2" else vf
        e, ed = q - qr, v - qdr
        # 2-3. TSM, desired acceleration
        g, gp = self.tsm(e)
        s = ed + p["eta_per_s"] * e + p["beta"] * g
        a_d = qddr - p["eta_per_s"] * ed - p["beta"] * gp * ed - p["k_per_s"] * s - e
        # 4, 4'. friction feed-forward, scaled
        f, Y, f_v = self.friction(v, qdr)
        if p["stribeck_velocity"] != "measured":
            f_v = f
        lam = self.applied_scale()
        f_l = lam * f + (lam ** p["friction_scale_dip_exponent"] - 1.0) * (f_v - f)
        # 5. robust terms
        u_u, adaptive = self.robust(Y, s)
        # 6. command
        self.lp += (1.0 if starting else self.a_t) * (tt - self.lp)
        alpha = p["torque_fb_direct_share"]
        tau_fb = alpha * tt + (1.0 - alpha) * self.lp
        tau_c = tau_fb + f_l + self.J * (a_d - self.x[2]) + u_u + adaptive
        # 7. limit, adaptation
        tau_a = self.limit_and_adapt(tau_c, Y, s)
        # 8. ESO
        ramp = p["eso_ramp_s"]
        w0 = p["eso_omega0_rad_s"] * ((0.2 + 0.8 * self.t / ramp) if self.t < ramp else 1.0)
        if self.mut == "no-eso-ramp":
            w0 = p["eso_omega0_rad_s"]
        u_e = b0 * (tau_a - (tau_fb if self.mut == "eso-fed-feedback" else tt) - f_l)
        x1, x2, x3 = self.x
        eps = q - x1
        self.x = np.array([x1 + h * (x2 + 3.0 * w0 * eps),
                           x2 + h * (x3 + u_e + 3.0 * w0 * w0 * eps),
                           x3 + h * w0 ** 3 * eps])
        # 9. friction-scale observer
        if self.t >= ramp:
            f0 = p["friction_scale_floor_nm"]
            nxt = self.lam_hat - h * p["friction_scale_gain_per_s"] * (self.x[2] / b0) * f_v / (
                f_v * f_v + f0 * f0)
            self.lam_hat = min(p["friction_scale_max"], max(p["friction_scale_min"], nxt))
        self.t += h
        return tau_a

    def step_baseline(self, q, tau_s, ref):
        p = self.p
        qr, qdr, qddr = ref
        lam = p["eta_per_s"]
        v = self.velocity(q)
        e, ed = q - qr, v - qdr
        r = ed + lam * e
        f, Y, _ = self.friction(v, qdr)
        u_u, adaptive = self.robust(Y, r)
        if self.kind == "baseline-sat":
            sw = sat(r / p["baseline_eps_h_rad_s"])
        else:
            sw = (r > 0) - (r < 0)
        tau_c = (tau_s / self.gamma + f + self.J * (qddr - 2.0 * lam * ed - lam * lam * e) + u_u
                 + adaptive - p["baseline_rho_h_nm"] * sw)
        return self.limit_and_adapt(tau_c, Y, r)


# ---- replay ----

def replay(frames, joints, kind, cycles, path, mutation=None):
    """Per joint: [(cycle, firmware counts, second-law counts)]."""
    n = len(joints)
    laws = [Law(p, kind, mutation) for p, _ in joints]
    started = [False] * n
    pending = [False] * n    # NMT start seen
    start_all = False
    sample = [None] * n      # (counter, q, tau_s) of the last SENSOR
    last_step = [None] * n
    counter = None
    out = [[] for _ in range(n)]
    for fid, data in frames:
        if fid == 0x080:
            counter = int.from_bytes(data[0:4], "little")
        elif fid == 0x000 and len(data) == 2 and data[0] == 1:  # NMT start, node 0: all
            start_all = True
            for j in range(n):
                if data[1] not in (0, j + 1):
                    continue
                pending[j] = True
                if sample[j] is not None and not started[j]:
                    c, q, ts = sample[j]
                    h = joints[j][0]["period_s"]
                    laws[j].start(q, ts, joints[j][1].at(c * h))
                    started[j], last_step[j] = True, c
        elif 0x181 <= fid < 0x181 + n and counter is not None:
            j = fid - 0x181
            if data[5] != counter & 0xFF:
                fail(path, f"SENSOR {fid:#x} answers cycle {data[5]}, not {counter & 0xFF}")
            q = signed(int.from_bytes(data[0:3], "little"), 24) * POSITION_LSB_RAD
            ts = signed(int.from_bytes(data[3:5], "little"), 16) * TORQUE_LSB_NM
            sample[j] = (counter, q, ts)
            if pending[j] and not started[j]:  # the start overtook the first sample
                h = joints[j][0]["period_s"]
                laws[j].start(q, ts, joints[j][1].at(counter * h))
                started[j], last_step[j] = True, counter
        elif 0x201 <= fid < 0x201 + n and counter is not None:
            j = fid - 0x201
            enabled = bool(data[3] & 0x10)
            fw = signed(int.from_bytes(data[0:2], "little"), 16)
            if not started[j] or not enabled or len(out[j]) >= cycles:
                continue
            c, q, ts = sample[j]
            if c != counter or c != last_step[j] + 1:
                fail(path, f"joint {j + 1}: cycle {counter} without its sample right after the "
                     "last: coasting is not in the second law")
            last_step[j] = c
            h = joints[j][0]["period_s"]
            tau = laws[j].step(q, ts, joints[j][1].at(c * h))
            out[j].append((c, fw, quantise(tau, COMMAND_LSB_NM, 32767)))
    if not start_all:
        fail(path, "no NMT start")
    return out


# Details of docs/control-law.md done otherwise, one at a time: each must
# disagree with the firmware beyond the tolerance, or the comparison would not
# notice the document leaving it out.
MUTATIONS = {
    "lowpass-euler": "both low-passes forward Euler (a = 2 pi fc h) instead of 1 - e^(-2 pi fc h)",
    "no-start-rule": "the torque feedback's low-pass not following the sample for the first 0.3 s",
    "no-eso-ramp": "the ESO at its whole bandwidth from the first step",
    "no-sensor-sync": "no step 0: the ESO's last input left uncorrected",
    "velocity-start-at-rest": "the velocity filter started at rest (v = 0, last angle = q)",
    "eso-fed-feedback": "the ESO's known input with the fed-back torque instead of the whole",
}


def sharpness(frames, joints, a):
    ok = True
    for m, what in MUTATIONS.items():
        out = replay(frames, joints, a.controller, a.cycles, a.trace, m)
        worst = max(abs(fw - me) for rows in out for _, fw, me in rows)
        caught = worst > TOLERANCE_COUNTS
        ok = ok and caught
        print(f"{m}: max |diff| {worst} counts: {'caught' if caught else 'NOT CAUGHT'} ({what})")
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench")
    ap.add_argument("trace")
    ap.add_argument("situation")
    ap.add_argument("controller", choices=["adrc", "baseline-sgn", "baseline-sat"])
    ap.add_argument("--cycles", type=int, default=1000000,
                    help="compare at most this many COMMANDs per joint")
    ap.add_argument("--min-cycles", type=int, default=1000,
                    help="fail when fewer COMMANDs than this were compared per joint")
    ap.add_argument("--sharpness", action="store_true",
                    help="instead: each of MUTATIONS (a documented detail done otherwise) "
                    "must disagree beyond the tolerance")
    a = ap.parse_args()
    joints = joint_setup(a.bench, a.situation)
    frames = read_frames(a.trace)
    if a.sharpness:
        return sharpness(frames, joints, a)
    out = replay(frames, joints, a.controller, a.cycles, a.trace)
    ok = True
    name = os.path.basename(a.trace)
    for j, rows in enumerate(out):
        if len(rows) < a.min_cycles:
            print(f"{name} joint {j + 1}: only {len(rows)} COMMANDs compared (< {a.min_cycles})")
            ok = False
            continue
        d = np.array([abs(fw - me) for _, fw, me in rows])
        worst = int(d.argmax())
        print(f"{name} joint {j + 1}: {len(rows)} COMMANDs, max |diff| {d.max()} counts "
              f"(cycle {rows[worst][0]}: firmware {rows[worst][1]}, second law {rows[worst][2]}), "
              f"{int((d > 0).sum())} differ, tolerance {TOLERANCE_COUNTS}")
        if d.max() > TOLERANCE_COUNTS:
            ok = False
            bad = next(r for r in rows if abs(r[1] - r[2]) > TOLERANCE_COUNTS)
            print(f"  first beyond tolerance: cycle {bad[0]}: firmware {bad[1]}, "
                  f"second law {bad[2]}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
