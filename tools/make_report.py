#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Figures and report.md from an mrm-lab results folder.

For every situation it draws, like the paper's figures 4-19: position
tracking (q and q_des), position error, velocity error and control torque;
rows are the joints, columns the existing method (baseline-sgn) and the
proposed one (adrc), on the same y scale per row so they can be compared at a
glance; human-contact windows (metrics.json "events") are shaded.

Long series (120 s at 1 kHz) are reduced to min/max pairs per bucket: a
plain decimation would drop a 30 ms tap, the envelope keeps it.

Python standard library + gnuplot only (Debian 12: python3, gnuplot-nox).
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

PAPER_ORDER = ["delighting", "sadness", "fusion"]
SETTLE_S = 5.0  # sim_bus/metrics.h MetricsOptions::settle_s
SITUATION_TITLE = {"delighting": "situation one (delighting)",
                   "sadness": "situation two (sadness)",
                   "fusion": "situation three (fusion)"}
CONTROLLER_TITLE = {"baseline-sgn": "existing method (baseline-sgn)",
                    "baseline-sat": "baseline with saturation (baseline-sat)",
                    "adrc": "proposed method (adrc)"}
# (key, title, y label, paper figures: situation -> (existing, proposed))
QUANTITIES = [
    ("tracking", "position tracking", "q [rad]",
     {"delighting": ("4", "6"), "sadness": ("-", "8"), "fusion": ("-", "10")}),
    ("pos_err", "position error q - q_d", "e [rad]",
     {"delighting": ("5", "7"), "sadness": ("-", "9"), "fusion": ("-", "11")}),
    ("vel_err", "velocity error qdot - qdot_d", "e_v [rad/s]",
     {"delighting": ("12", "13"), "sadness": ("-", "14"), "fusion": ("-", "15")}),
    ("torque", "control torque (motor side)", "tau [Nm]",
     {"delighting": ("16", "17"), "sadness": ("-", "18"), "fusion": ("-", "19")}),
]
EVENT_COLOR = {"handshake": "#bcdcff", "tap": "#ffb866", "beating": "#ffd199"}


def minmax_decimate(t, y, buckets):
    """Keeps the min and the max of each bucket, in time order."""
    n = len(t)
    if n <= 2 * buckets:
        return list(zip(t, y))
    out = []
    step = n / buckets
    for b in range(buckets):
        lo, hi = int(b * step), int((b + 1) * step)
        if hi <= lo:
            continue
        seg = range(lo, hi)
        imin = min(seg, key=lambda i: y[i])
        imax = max(seg, key=lambda i: y[i])
        for i in sorted({imin, imax}):
            out.append((t[i], y[i]))
    return out


def read_run(path, joints_hint=None):
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = {name: i for i, name in enumerate(header)}
        data = {name: [] for name in header}
        for r in rows:
            if not r or r[0].startswith("#"):
                continue
            for name, i in cols.items():
                data[name].append(float(r[i]))
    n = 0
    while f"q{n + 1}" in data:
        n += 1
    return data, n


def series(data, j):
    t = data["t"]
    q, qd = data[f"q{j}"], data[f"q_des{j}"]
    v, vd = data[f"qdot{j}"], data[f"qdot_des{j}"]
    return {
        "t": t,
        "q": q,
        "q_des": qd,
        "pos_err": [a - b for a, b in zip(q, qd)],
        "vel_err": [a - b for a, b in zip(v, vd)],
        "torque": data[f"tau{j}"],
    }


def write_block(f, pts):
    for t, y in pts:
        f.write(f"{t:.4f} {y:.7g}\n")
    f.write("\n\n")


def padded_range(values, symmetric=False):
    lo, hi = min(values), max(values)
    if symmetric:
        m = max(abs(lo), abs(hi)) or 1e-9
        return -1.08 * m, 1.35 * m  # headroom for the key
    span = (hi - lo) or max(abs(hi), 1e-9)
    return lo - 0.06 * span, hi + 0.25 * span  # headroom for the key


def gp_quote(s):
    s = s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return '"' + s + '"'


def plot_situation(sit, runs, events, quantity, work, out_png, buckets, terminal):
    key, qtitle, ylabel, figs = quantity
    controllers = [c for c in ("baseline-sgn", "adrc") if c in runs]
    njoints = min(runs[c][1] for c in controllers)
    # Data files: one per controller and joint, blocks 0 = value, 1 = q_des.
    ranges, peaks, clipped, files = {}, {}, {}, {}
    for c in controllers:
        data, _ = runs[c]
        for j in range(1, njoints + 1):
            s = series(data, j)
            name = os.path.join(work, f"{sit}_{c}_{key}_j{j}.dat")
            with open(name, "w") as f:
                val = s["q"] if key == "tracking" else s[key]
                write_block(f, minmax_decimate(s["t"], val, buckets))
                if key == "tracking":
                    write_block(f, minmax_decimate(s["t"], s["q_des"], buckets))
            files[(c, j)] = name
            vals = val + (s["q_des"] if key == "tracking" else [])
            # Each panel on its own scale (the proposed method's error is often
            # 10x smaller and would be a flat line on a shared one); the peak
            # in the title keeps the comparison honest.
            # The y scale and the peak come from t >= SETTLE_S (where the
            # metrics start): the start-up transient would flatten the rest of
            # the proposed method's curve; it is clipped and said so.
            err = s[key] if key != "tracking" else s["pos_err"]
            late = [i for i, t in enumerate(s["t"]) if t >= SETTLE_S] or list(range(len(err)))
            scale_vals = vals if key == "tracking" else [err[i] for i in late]
            ranges[(c, j)] = padded_range(scale_vals, symmetric=(key != "tracking"))
            peaks[(c, j)] = max(abs(err[i]) for i in late)
            clipped[(c, j)] = key != "tracking" and max(abs(v) for v in err) > ranges[(c, j)][1]
    width = 760 * len(controllers)
    height = 360 * njoints + 90
    lines = [
        f"set terminal {terminal} size {width},{height} font 'Sans,11'",
        f"set output {gp_quote(out_png)}",
        "set grid lc rgb '#dddddd'",
        "set key top right horizontal opaque box lc rgb '#bbbbbb'",
        "set xlabel 't [s]'",
        f"set ylabel {gp_quote(ylabel)}",
        "set format y '%.3g'",
        f"set multiplot layout {njoints},{len(controllers)} columnsfirst title "
        + gp_quote(f"{SITUATION_TITLE.get(sit, sit)}: {qtitle}") + " font 'Sans,14'",
    ]
    t_end = max(runs[c][0]["t"][-1] for c in controllers)
    for ci, c in enumerate(controllers):
        fig_no = figs.get(sit, ("-", "-"))[1 if c == "adrc" else 0]
        for j in range(1, njoints + 1):
            panel = f"({chr(ord('a') + j - 1)}) joint {j}, {CONTROLLER_TITLE.get(c, c)}"
            if fig_no != "-":
                panel += f"  [paper fig. {fig_no}{chr(ord('a') + j - 1)}]"
            unit = ylabel.split("[")[-1].rstrip("]")
            what = "peak |q - q_d|" if key == "tracking" else "peak"
            panel += f"\n{what} = {peaks[(c, j)]:.3g} {unit} for t >= {SETTLE_S:g} s"
            if clipped[(c, j)]:
                panel += " (start transient clipped)"
            lines.append(f"set title {gp_quote(panel)}")
            lo, hi = ranges[(c, j)]
            lines.append(f"set yrange [{lo:.6g}:{hi:.6g}]")
            lines.append(f"set xrange [0:{t_end:.6g}]")
            lines.append("unset object")
            lines.append("unset label")
            for k, ev in enumerate(events):
                color = EVENT_COLOR.get(ev["kind"], "#e0e0e0")
                end = max(ev["end_s"], ev["start_s"] + 0.008 * t_end)  # a 30 ms tap: keep it visible
                lines.append(f"set object {k + 1} rect from {ev['start_s']:.4f}, graph 0 to "
                             f"{end:.4f}, graph 1 behind fc rgb '{color}' fs solid 0.6 noborder")
            # One label per kind, so the shading explains itself.
            seen = set()
            for k, ev in enumerate(events):
                if ev["kind"] in seen:
                    continue
                seen.add(ev["kind"])
                lines.append(f"set label {k + 1} {gp_quote(ev['kind'])} at {ev['start_s']:.4f}, "
                             "graph 0.94 offset 0.3,0 font 'Sans,9' tc rgb '#885500' front")
            f = gp_quote(files[(c, j)])
            color = "#c0392b" if c != "adrc" else "#1f5fbf"
            if key == "tracking":
                lines.append(f"plot {f} index 1 w l lw 2.2 lc rgb '#999999' dt 2 t 'q_d (desired)', "
                             f"{f} index 0 w l lw 1.2 lc rgb '{color}' t 'q'")
            else:
                lines.append(f"plot {f} index 0 w l lw 1 lc rgb '{color}' t '{c}'")
    lines.append("unset multiplot")
    gp = os.path.join(work, f"{sit}_{key}.gp")
    with open(gp, "w") as f:
        f.write("\n".join(lines) + "\n")
    subprocess.run(["gnuplot", gp], check=True)


def fmt(v):
    if isinstance(v, (int,)) and not isinstance(v, bool):
        return str(v)
    if isinstance(v, float):
        if v == 0:
            return "0"
        return f"{v:.3e}" if abs(v) < 1e-2 or abs(v) >= 1e4 else f"{v:.4f}"
    return str(v)


def metrics_tables(metrics):
    cols = [("max_abs_pos_err_rad", "max \\|e\\| [rad]"), ("rms_pos_err_rad", "rms e [rad]"),
            ("max_abs_vel_err_quiet_rad_s", "max \\|e_v\\| quiet [rad/s]"),
            ("p99_abs_vel_err_rad_s", "p99 \\|e_v\\| [rad/s]"),
            ("rms_vel_err_rad_s", "rms e_v [rad/s]"), ("torque_tv_nm_s", "torque TV [Nm/s]"),
            ("torque_hf_power_share", "torque > 20 Hz share"),
            ("saturation_fraction", "saturated")]
    out = ["| situation | controller | joint | " + " | ".join(c[1] for c in cols) + " |",
           "|---|---|---:|" + "---:|" * len(cols)]
    for m in metrics:
        out.append(f"| {m['situation']} | {m['controller']} | {m['joint']} | "
                   + " | ".join(fmt(m.get(k, float('nan'))) for k, _ in cols) + " |")
    ev = ["| situation | controller | joint | event | window [s] | peak \\|e\\| [rad] | "
          "peak \\|e_v\\| [rad/s] | recovery [s] |", "|---|---|---:|---|---|---:|---:|---:|"]
    for m in metrics:
        for e in m.get("events", []):
            ev.append(f"| {m['situation']} | {m['controller']} | {m['joint']} | {e['kind']} | "
                      f"{e['start_s']:.2f} - {e['end_s']:.2f} | {fmt(e['peak_abs_pos_err_rad'])} | "
                      f"{fmt(e['peak_abs_vel_err_rad_s'])} | {fmt(e['recovery_s'])} |")
    return "\n".join(out), "\n".join(ev) if len(ev) > 2 else "(no events)"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="Writes OUT/<situation>_<quantity>.png and OUT/report.md.")
    ap.add_argument("results", help="mrm-lab output folder (CSV files + metrics.json)")
    ap.add_argument("--out", help="output folder (default: RESULTS/report)")
    ap.add_argument("--points", type=int, default=1500,
                    help="min/max buckets per curve (default 1500)")
    args = ap.parse_args()
    res = args.results
    out = args.out or os.path.join(res, "report")
    mpath = os.path.join(res, "metrics.json")
    if not os.path.exists(mpath):
        sys.exit(f"make-report: {mpath} not found (run mrm-lab run --out {res} first)")
    with open(mpath) as f:
        metrics = json.load(f)
    os.makedirs(out, exist_ok=True)
    work = os.path.join(out, "data")
    os.makedirs(work, exist_ok=True)
    term = "pngcairo"
    probe = subprocess.run(["gnuplot", "-e", "set terminal pngcairo"], capture_output=True, text=True)
    if probe.returncode != 0 or "unknown" in probe.stderr.lower():
        term = "png"  # gnuplot built without cairo

    situations = []
    for m in metrics:
        if m["situation"] not in situations:
            situations.append(m["situation"])
    situations.sort(key=lambda s: (PAPER_ORDER.index(s) if s in PAPER_ORDER else 99, s))
    md = [f"# Results: {os.path.abspath(res)}", ""]
    if metrics:
        m0 = metrics[0]
        md += [f"Bench `{m0.get('bench', '?')}`, bus `{m0.get('bus', '?')}`, disturbance mode "
               f"{m0.get('disturbance_mode', '?')}, sensor model {m0.get('sensor_model', '?')}, "
               f"control period {m0.get('period_s', 0) * 1e3:g} ms. Metrics are on the simulator's "
               f"true states from t >= 5 s (sim_bus/metrics.h); \"quiet\" excludes +-3 s around "
               f"events. Shaded in the figures: the human-contact windows.", ""]
    md += ["## Metrics", ""]
    table, events = metrics_tables(metrics)
    md += [table, "", "### Human-contact events", "", events, ""]
    made = 0
    for sit in situations:
        runs = {}
        for c in ("baseline-sgn", "adrc"):
            p = os.path.join(res, f"{sit}_{c}.csv")
            if os.path.exists(p):
                runs[c] = read_run(p)
        if not runs:
            print(f"make-report: no CSV for {sit} (baseline-sgn / adrc): skipped", file=sys.stderr)
            continue
        evs = next((m.get("events", []) for m in metrics if m["situation"] == sit), [])
        md += [f"## {SITUATION_TITLE.get(sit, sit).capitalize()}", ""]
        for q in QUANTITIES:
            png = f"{sit}_{q[0]}.png"
            plot_situation(sit, runs, evs, q, work, os.path.join(out, png), args.points, term)
            made += 1
            figs = q[3].get(sit)
            ref = ""
            if figs:
                refs = [f"fig. {n} ({w})" for n, w in zip(figs, ("existing", "proposed")) if n != "-"]
                ref = " Paper: " + ", ".join(refs) + "."
            md += [f"![{sit} {q[1]}]({png})", "",
                   f"*{SITUATION_TITLE.get(sit, sit).capitalize()}, {q[1]}; rows: joints, "
                   f"columns: {', '.join(CONTROLLER_TITLE.get(c, c) for c in runs)}.{ref}*", ""]
    with open(os.path.join(out, "report.md.tmp"), "w") as f:
        f.write("\n".join(md) + "\n")
    os.replace(os.path.join(out, "report.md.tmp"), os.path.join(out, "report.md"))
    shutil.rmtree(work, ignore_errors=True)
    print(f"make-report: {made} figures and {os.path.join(out, 'report.md')}")


if __name__ == "__main__":
    main()
