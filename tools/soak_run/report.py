# SPDX-License-Identifier: Apache-2.0
"""tools/soak, after the boot: every life's counters, the memory over time,
the SYNC jitter, cyclictest's figure, and the anomalies."""
import csv
import json
import os
import re

# mrm-sim keeps every cycle's record for its metrics by design: per cycle one
# double plus six doubles and a byte per joint (MetricsAccumulator::bytes_kept,
# sim_bus/metrics.h). That growth is the sim's allowance beside the bound.
def sim_bytes_kept(cycles, joints):
    return cycles * (8 + joints * (6 * 8 + 1))


def percentiles(xs, qs=(50, 99, 99.9)):
    if not xs:
        return {}
    s = sorted(xs)
    r = {f"p{q:g}": s[min(len(s) - 1, int(q / 100.0 * len(s)))] for q in qs}
    r["max"] = s[-1]
    r["n"] = len(s)
    return r


def sync_jitter(path, period_s):
    """|gap - period| between consecutive SYNCs of one master (counter c then
    c + 1), from candump's kernel receive timestamps, in microseconds."""
    dev, gaps, prev, runs = [], [], None, []  # runs: [t0, c0, t, c] per master life
    pat = re.compile(r"^\((\d+\.\d+)\) \S+ 080##?(?:[0-9A-Fa-f](?=[0-9A-Fa-f]{8}$))?([0-9A-Fa-f]{8})")
    for ln in open(path):
        m = pat.match(ln)
        if not m:
            continue
        t, d = float(m.group(1)), m.group(2)
        c = int(d[6:8] + d[4:6] + d[2:4] + d[0:2], 16)
        if prev and c == prev[1] + 1:
            g = (t - prev[0]) * 1e6
            gaps.append(g)
            dev.append(abs(g - period_s * 1e6))
            runs[-1][2:] = [t, c]
        elif not prev or c <= prev[1]:  # a new master counts from 0
            runs.append([t, c, t, c])
        prev = (t, c)
    # The SYNC clock's mean period against the nominal over each master's
    # life (kernel receive stamps, CLOCK_REALTIME), parts per million: the
    # master's deadlines are absolute (deadline += period), so it drifts by
    # nothing but the first and last SYNC's wake-up latency over the life.
    drift = [((r[2] - r[0]) / ((r[3] - r[1]) * period_s) - 1) * 1e6 for r in runs
             if r[3] - r[1] >= 100]
    return percentiles(dev), percentiles(gaps), drift


def sync_silences(path):
    """Seconds without SYNC at each change of master (the counter starting
    again): the last SYNC of one master to the first of the next, in order."""
    out, prev = [], None
    pat = re.compile(r"^\((\d+\.\d+)\) \S+ 080##?(?:[0-9A-Fa-f](?=[0-9A-Fa-f]{8}$))?([0-9A-Fa-f]{8})")
    for ln in open(path):
        m = pat.match(ln)
        if not m:
            continue
        t, d = float(m.group(1)), m.group(2)
        c = int(d[6:8] + d[4:6] + d[2:4] + d[0:2], 16)
        if prev and c <= prev[1]:
            out.append(t - prev[0])
        prev = (t, c)
    return out


def cyclictest_figure(out):
    """Percentiles of cyclictest's wake-up latency (us) from its histogram."""
    h = os.path.join(out, "cyclictest_hist.txt")
    if not os.path.exists(h):
        return {"error": "no cyclictest histogram"}
    buckets, over, mx, total = [], 0, None, 0
    for ln in open(h):
        if ln.startswith("#"):
            m = re.match(r"# Histogram Overflows: *(\d+)", ln)
            if m:
                over = int(m.group(1))
            m = re.match(r"# Max Latencies: *(\d+)", ln)
            if m:
                mx = int(m.group(1))
            continue
        f = ln.split()
        if len(f) >= 2:
            buckets.append((int(f[0]), int(f[1])))
            total += int(f[1])
    total += over
    r = {"n": total, "max": mx, "overflows": over}
    for q in (50, 99, 99.9):
        want, acc, val = q / 100.0 * total, 0, None
        for us, c in buckets:
            acc += c
            if acc >= want:
                val = us
                break
        r[f"p{q:g}"] = val if val is not None else f">{len(buckets) - 1}"
    return r


def rss_by_life(out):
    lives = {}
    with open(os.path.join(out, "rss.csv")) as f:
        for row in csv.DictReader(f):
            lives.setdefault((row["role"], int(row["life"])), []).append(
                (float(row["t_s"]), int(row["rss_kib"])))
    return lives


def analyse(out, plan, names):
    """names: the anomaly counters of a joint, the sim and the master (from an
    in-process run's metrics.json: the tables' own kAnomaly rows)."""
    events = [json.loads(ln) for ln in open(os.path.join(out, "events.jsonl"))]
    anomalies = [f"{e.get('role', '')} {e['what']}" for e in events if e["kind"] == "anomaly"]
    starts = {(e["role"], e["life"]): e["t"] for e in events if e["kind"] == "start"}
    stops = {(e["role"], e["life"]): e for e in events if e["kind"] == "stop"}
    restart_events = [e for e in events if e["kind"] == "restart"]
    silences = sync_silences(os.path.join(out, "sync.log"))
    master_lives = sorted((starts[k], stops.get(k, {}).get("t", 1e18))
                          for k in starts if k[0] == "master")
    lives = []
    for (role, life), t0 in sorted(starts.items(), key=lambda kv: kv[1]):
        st_path = os.path.join(out, "lives", f"{role}.{life}", "stats.json")
        stop = stops.get((role, life))
        L = {"role": role, "life": life, "start_s": t0, "stop_s": stop and stop["t"],
             "rc": stop and stop["rc"]}
        if stop is None:
            anomalies.append(f"{role}.{life}: never stopped")
        elif stop["rc"] != 143:
            anomalies.append(f"{role}.{life}: exit status {stop['rc']} (want 143, SIGTERM)")
        try:
            s = json.load(open(st_path))
        except (OSError, ValueError) as e:
            anomalies.append(f"{role}.{life}: no stats ({e})")
            lives.append(L)
            continue
        L["stats"] = s
        kind = "master" if role == "master" else "sim" if role == "sim" else "joint"
        # What the schedule does to the amplifiers (the sim), counted per
        # event: a stopping joint's torque-off COMMAND is a second one in its
        # last cycle (doubled); a fresh joint's alive counter starts over, so
        # its first COMMAND is refused (rejected, stale) and that cycle closes
        # without it (missed); and a SYNC silence longer than sync_timeout_s
        # makes every joint send one torque-off COMMAND for its last cycle
        # (JointModule::hrt_on_sync_timeout): doubled for the sim that held
        # that cycle, late for a sim started in the silence (no cycle open).
        allow = {}
        # A joint reads the silence on its own clock, after its wake-ups: a
        # silence within 0.25 s below the timeout may fire its watchdog too.
        long_s = plan["sync_timeout_s"] - 0.25
        if kind == "sim":
            end = stop["t"] if stop else 1e18
            n = sum(1 for e in events if e["kind"] == "stop" and e["role"].startswith("joint")
                    and e["why"] == "restart" and t0 < e["t"] < end)
            # Torque-offs of a long silence: every joint that saw the old
            # master's SYNC (not the one restarted in it: its fresh process
            # never did).
            offs = sum(plan["joints"] - (1 if e["role"].startswith("joint") else 0)
                       for e, sil in zip(restart_events, silences)
                       if sil > long_s and t0 < e["t"] < end and
                       e["role"] != "sim")
            born = any(sil > long_s and e["role"] == "sim" and
                       0 <= t0 - e["t"] < 60 for e, sil in zip(restart_events, silences))
            allow = {"doubled": n + offs, "rejected": n, "stale": n, "missed": n,
                     "late": plan["joints"] if born else 0}
            L["allowed_by_restarts"] = allow
        for name in names[kind]:
            v = s.get(name)
            if v is None:
                anomalies.append(f"{role}.{life}: stats have no '{name}'")
            elif v > allow.get(name, 0):
                anomalies.append(f"{role}.{life}: {name} = {v}" +
                                 (f" (allowed {allow[name]})" if name in allow else ""))
        if kind == "joint" and s.get("fault") != "none":
            anomalies.append(f"{role}.{life}: ended with fault {s.get('fault')}")
        if kind == "master":
            tm = s.get("timing", {})
            if tm.get("overruns", 0):
                anomalies.append(f"master.{life}: {tm['overruns']} SYNC periods overran "
                                 f"({tm.get('missed_cycles')} missed), wake-up max "
                                 f"{tm['wake_us']['max']:.0f} us")
            if s.get("end") != "stopped":
                anomalies.append(f"master.{life}: ended '{s.get('end')}' (want stopped)")
            for node, ns in s.get("nodes", {}).items():
                if ns.get("emcys") or ns.get("lost") or ns.get("bad_frames"):
                    anomalies.append(f"master.{life}: node {node} emcys {ns.get('emcys')} "
                                     f"lost {ns.get('lost')} bad_frames {ns.get('bad_frames')}")
        lives.append(L)
    # Memory: growth of each life from its first sample after the warm-up.
    rss = rss_by_life(out)
    mem = []
    for (role, life), samples in sorted(rss.items()):
        t0 = starts.get((role, life), samples[0][0])
        warm = [x for x in samples if x[0] >= t0 + plan["warmup_s"]]
        if len(warm) < 2:
            continue
        first, last = warm[0][1], warm[-1][1]
        allow_kib = plan["rss_growth_kib"]
        if role == "sim":
            L = next((x for x in lives if x["role"] == "sim" and x["life"] == life), {})
            allow_kib += sim_bytes_kept(L.get("stats", {}).get("cycles", 0), plan["joints"]) / 1024
        m = {"role": role, "life": life, "first_kib": first, "last_kib": last,
             "max_kib": max(x[1] for x in warm), "growth_kib": last - first,
             "span_s": round(warm[-1][0] - warm[0][0], 1), "allowed_kib": round(allow_kib)}
        mem.append(m)
        if last - first > allow_kib:
            anomalies.append(f"{role}.{life}: resident memory grew {last - first} KiB in "
                             f"{m['span_s']} s (bound {allow_kib:.0f} KiB)")
    jit, gaps, drift = sync_jitter(os.path.join(out, "sync.log"), plan["sync_period_s"])
    restarts = [e["role"] for e in restart_events]
    ops = [e["after_s"] for e in events if e["kind"] == "operational"]
    return {"anomalies": anomalies, "lives": lives, "memory": mem, "sync_jitter_us": jit,
            "sync_gap_us": gaps, "sync_rate_ppm": drift, "sync_silences_s": silences, "cyclictest_us": cyclictest_figure(out) if plan["cyclictest"]
            else None, "restarts": restarts, "operational_after_reset_s": percentiles(ops)}


def fmt(r, plan):
    L = []
    w = L.append
    w(f"soak: {plan['duration_s']:g} s wall, {plan['joints']} joints ({plan['config_name']}), "
      f"SYNC every {plan['sync_period_s'] * 1e3:g} ms (real-time master, each SYNC one "
      f"{plan['period_s'] * 1e3:g} ms control period), restart every "
      f"{plan['restart_every_s']:g} s; host load average {plan.get('load', '?')} at the start, "
      f"{plan.get('load_end', '?')} at the end, {os.cpu_count()} host CPUs")
    w(f"restarts: {len(r['restarts'])} ({', '.join(r['restarts']) or 'none'}); arm operational "
      f"again after the NMT reset: {r['operational_after_reset_s']}")
    w("SYNC silences at the restarts (s; longer than sync_timeout_s "
      f"{plan['sync_timeout_s']:g} s: every joint sends a torque-off): " +
      " ".join(f"{x:.1f}" for x in r.get("sync_silences_s", [])))
    w("counters (each life; every anomaly counter of the tables, the nonzero ones):")
    for x in r["lives"]:
        s = x.get("stats", {})
        keep = {k: v for k, v in s.items() if isinstance(v, (int, float)) and v}
        if x["role"] == "master":
            tm = s.get("timing", {})
            keep = {k: s.get(k) for k in ("syncs", "frames", "rx_errors", "sync_tx_failures",
                                          "nmt_tx_failures")}
            keep.update({"overruns": tm.get("overruns"), "missed": tm.get("missed_cycles"),
                         "wake_p99_us": tm.get("wake_us", {}).get("p99"),
                         "wake_max_us": tm.get("wake_us", {}).get("max")})
        allow = x.get("allowed_by_restarts")
        w(f"  {x['role']}.{x['life']} [{x['start_s']}-{x['stop_s']} s, exit {x['rc']}]: " +
          " ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in keep.items()) +
          (f" (allowed by the schedule: {', '.join(f'{k} {v}' for k, v in allow.items())})"
           if allow else ""))
    w("resident memory (KiB, from the first sample after the warm-up to the last):")
    for m in r["memory"]:
        w(f"  {m['role']}.{m['life']}: {m['first_kib']} -> {m['last_kib']} (max {m['max_kib']}, "
          f"growth {m['growth_kib']:+d} in {m['span_s']} s, bound {m['allowed_kib']})")
    j, g, c = r["sync_jitter_us"], r["sync_gap_us"], r["cyclictest_us"]

    def pc(d):
        return " ".join(f"{k} {v:.0f}" if isinstance(v, float) else f"{k} {v}"
                        for k, v in d.items()) if d else "none"
    w(f"SYNC jitter |gap - period| us (candump, kernel stamps): {pc(j)}")
    w(f"SYNC gap us: {pc(g)}")
    d = r.get("sync_rate_ppm") or []
    if d:
        w(f"SYNC mean period against the nominal, per master life (ppm; bounded by the "
          f"first and last wake-up latency over the life's length): "
          f"{' '.join(f'{x:+.1f}' for x in d)}")
    ms = [x["stats"]["timing"]["wake_us"] for x in r["lives"]
          if x["role"] == "master" and "stats" in x]
    if ms:
        w("master wake-up latency us (its own, per life): " +
          "; ".join(f"p50 {m['p50']} p99 {m['p99']} p99.9 {m['p999']} max {m['max']:.0f}"
                    for m in ms))
    if c is not None:
        w(f"cyclictest wake-up latency us (same VM, same period, same time): {pc(c)}")
    w(f"anomalies: {len(r['anomalies'])}")
    for a in r["anomalies"]:
        w(f"  {a}")
    return "\n".join(L) + "\n"
