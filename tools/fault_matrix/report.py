# SPDX-License-Identifier: Apache-2.0
"""The matrix's table (one line per row and joint, then every nonzero
counter) and its plot of tracking against loss rate."""
import shutil
import subprocess


def fmt_table(rows, clean_ref, joints):
    hdr = (f"{'row':<22} {'j':>1} {'max|e|':>8} {'x clean':>7} {'rms e':>8} {'x clean':>7} "
           f"{'lostS':>5} {'lostC':>5} {'held':>5} {'unexpl':>6} {'rej':>5} {'faults':>6} "
           f"{'safe@cyc':>8} {'recov@':>7} {'ampBad':>6} {'syncLost':>8} {'simMiss':>7} "
           f"{'lsTmo':>5} {'maxS->S':>7} {'maxCyc':>6}")
    units = (f"{'':<22} {'':>1} {'mrad':>8} {'':>7} {'mrad':>8} {'':>7} {'':>5} {'':>5} {'':>5} "
             f"{'':>6} {'':>5} {'':>6} {'':>8} {'cycle':>7} {'':>6} {'':>8} {'':>7} {'':>5} "
             f"{'s':>7} {'s':>6}")
    lines = [hdr, units]
    for r in rows:
        if "error" in r:
            lines.append(f"{r['name']:<22} {r['error']}")
            continue
        sim = r["anomalies"].get("sim", {})
        mst = r["anomalies"].get("master", {})
        for j in range(1, joints + 1):
            tr, jr = r["tracking"][j], r["joints"][j]
            ref = clean_ref.get(j)

            def x(a, b):
                return f"{a / b:.2f}" if b else "n/a"

            # A held cycle is explained by a lost SENSOR frame or a refused
            # one (e.g. the alive counter's jump after a loss); the rest came
            # from timing: a frame later than the guard (a host stall).
            unexpl = max(0, jr["held"] - jr["lost_sensor"] - jr["rejected"])
            safe = ",".join("?" if s is None else str(s) for s in jr["safe_cycles"]) or "-"
            lines.append(
                f"{r['name'] if j == 1 else '':<22} {j:>1} {tr['max_e'] * 1e3:8.3f} "
                f"{x(tr['max_e'], ref['max_e']) if ref else 'n/a':>7} {tr['rms_e'] * 1e3:8.3f} "
                f"{x(tr['rms_e'], ref['rms_e']) if ref else 'n/a':>7} {jr['lost_sensor']:>5} "
                f"{jr['lost_cmd']:>5} {jr['held']:>5} {unexpl:>6} {jr['rejected']:>5} "
                f"{jr['faults']:>6} {safe:>8} {str(jr['recovered_at'] or '-'):>7} "
                f"{r['amp_not_sent'][j]:>6} {r['sync_lost'] if j == 1 else '':>8} "
                f"{sim.get('missed', 0) if j == 1 else '':>7} "
                f"{(sim.get('lockstep_timeouts', 0) + mst.get('lockstep_timeouts', 0)) if j == 1 else '':>5} "
                f"{r['lat_sensor_max_s'] if j == 1 else 0:7.3f} {r['cycle_max_s'] if j == 1 else 0:6.3f}")
    lines.append("")
    lines.append("Every nonzero counter of each process (mrm-lab's anomalies), the bus recording's drops:")
    for r in rows:
        if "error" in r:
            continue
        parts = [f"{who}.{k}={v}" for who, ks in sorted(r["anomalies"].items())
                 for k, v in sorted(ks.items()) if v]
        parts.append(f"recorder_dropped={r['record_dropped']}")
        emcy = [f"j{j}:EMCY@{c}:{code}:detail{det}" for j in r["joints"]
                for (c, code, det) in r["joints"][j]["emcy"]]
        acts = [f"{a['action']}@SYNC{a['at_sync']}" for a in r.get("actions", [])]
        lines.append(f"  {r['name']:<22} {' '.join(parts + emcy + acts)} ({r['cycles']} cycles, "
                     f"{r['wall_s']:.0f} s)")
        for e in r.get("master_events", []):
            lines.append(f"  {'':<22} master: {e}")
        if r.get("lab_failed"):
            lines.append(f"  {'':<22} {r['lab_failed']}")
    return "\n".join(lines)


def plot(results, png, joints):
    """Tracking against loss rate (gnuplot, tools/make_report.py's style): each clean
    run at 0 (their spread is the noise) and each random-loss row at the share
    of SENSOR+COMMAND frames its trace lost."""
    pts = []
    for r in results:
        if "error" in r or not (r["name"].startswith("clean") or r["name"].startswith("loss_")):
            continue
        n = max(r["cycles"], 1)
        lost = sum(r["joints"][j]["lost_sensor"] + r["joints"][j]["lost_cmd"] for j in r["joints"])
        rate = 100.0 * lost / (2 * joints * n)
        pts.append((rate, r["name"], [r["tracking"][j] for j in range(1, joints + 1)]))
    if len(pts) < 2 or not shutil.which("gnuplot"):
        return False
    dat = png[:-4] + ".dat"
    with open(dat, "w") as f:
        f.write("# loss_pct row " + " ".join(f"max_e{j}_mrad rms_e{j}_mrad" for j in range(1, joints + 1)) + "\n")
        for rate, name, tr in sorted(pts):
            f.write(f"{rate:.4f} {name} " + " ".join(f"{t['max_e'] * 1e3:.6g} {t['rms_e'] * 1e3:.6g}" for t in tr) + "\n")
    colors = ["#1f5fbf", "#c0392b", "#27ae60", "#8e44ad"]
    term = "pngcairo" if subprocess.run(["gnuplot", "-e", "set terminal pngcairo"],
                                         capture_output=True).returncode == 0 else "png"
    plots = []
    for j in range(1, joints + 1):
        c = colors[(j - 1) % len(colors)]
        plots.append(f"'{dat}' u 1:{1 + 2 * j} w lp pt 7 lw 1.5 lc rgb '{c}' t 'joint {j} max |e|'")
        plots.append(f"'{dat}' u 1:{2 + 2 * j} w lp pt 5 dt 2 lw 1.5 lc rgb '{c}' t 'joint {j} rms e'")
    gp = "\n".join([
        f"set terminal {term} size 760,480 font 'Sans,11'",
        f"set output '{png}'",
        "set grid lc rgb '#dddddd'",
        "set key top left opaque box lc rgb '#bbbbbb'",
        "set xlabel 'frames lost on the trace (SENSOR + COMMAND) [%]'",
        "set ylabel 'position error [mrad]'",
        "set logscale y",
        "set title 'Lock-step bus bench under netem random loss (clean runs at 0)' font 'Sans,13'",
        "plot " + ", ".join(plots), ""])
    subprocess.run(["gnuplot"], input=gp.encode(), check=True)
    return True
