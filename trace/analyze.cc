// SPDX-License-Identifier: Apache-2.0
#include "trace/analyze.h"

#include <cmath>
#include <cstdio>

#include "firmware/protocol/codec.h"
#include "sim_bus/cycle_record.h"
#include "sim_bus/disturbance.h"
#include "trace/trace_input.h"

namespace mrm::trace {

namespace {

struct JointNow {
  bool have_q = false, have_tau = false;
  double q = 0.0, tau_f = 0.0, tau = 0.0;
};

}  // namespace

AnalyzeResult analyze(std::string_view log_text, const AnalyzeSpec& spec) {
  AnalyzeResult res;
  const sim::BenchConfig& bench = *spec.bench;
  const sim::Situation& sit = *spec.situation;
  const int n = bench.plant.n;
  const double h = bench.period_s;
  std::vector<control::SineTrajectory> traj;
  std::vector<double> tau_max;
  for (int i = 0; i < n; ++i) {
    traj.push_back(sim::joint_trajectory(bench, sit, i));
    tau_max.push_back(bench.control.at(sit.condition)[i].tau_max_nm);
  }
  const sim::DisturbanceProfile dist(
      bench.contacts_of(sit).handshakes, bench.contacts_of(sit).pulses,
      spec.seed ? spec.seed : sit.seed, bench.contacts_of(sit).pushes);
  sim::MetricsOptions mo;
  mo.settle_s = spec.settle_s;
  sim::MetricsAccumulator metrics(n, h, dist.windows(), mo);
  res.counts.assign(n, {});

  FILE* csv = nullptr;
  if (!spec.csv_path.empty()) {
    csv = std::fopen((spec.csv_path + ".tmp").c_str(), "w");
    if (!csv) {
      res.ok = false;
      res.error = "cannot create " + spec.csv_path + ".tmp";
      return res;
    }
    std::fputs("# measured on the bus (encoder q, backward-difference qdot), not true states\nt",
               csv);
    for (int i = 1; i <= n; ++i) {
      std::fprintf(csv, ",q%d,q_des%d,qdot%d,qdot_des%d,tau%d,tau_f%d", i, i, i, i, i, i);
    }
    std::fputc('\n', csv);
  }

  std::vector<JointNow> now(n);
  std::vector<double> q_prev(n, 0.0), tau_held(n, 0.0);
  std::vector<char> have_prev(n, 0);
  bool open = false;
  uint32_t counter = 0;
  sim::CycleRecord rec;
  rec.n = n;

  auto close_cycle = [&] {
    if (!open) return;
    const double t = static_cast<double>(counter) * h;
    rec.t = t;
    if (res.cycles == 0) res.t_first = t;
    res.t_last = t;
    ++res.cycles;
    for (int i = 0; i < n; ++i) {
      JointNow& j = now[i];
      sim::JointCycle& c = rec.joint[i];
      if (!j.have_q) ++res.counts[i].missing_sensor;  // the last measurement is held
      if (!j.have_tau) ++res.counts[i].missing_command;
      const double q = j.have_q ? j.q : q_prev[i];
      if (j.have_tau) tau_held[i] = j.tau;
      const control::JointReference r = traj[i].evaluate(t);
      c.q = q;
      c.q_des = r.q;
      c.qdot = have_prev[i] ? (q - q_prev[i]) / h : r.qd;
      c.qdot_des = r.qd;
      c.tau_nm = tau_held[i];
      if (j.have_q) c.tau_sensor_nm = j.tau_f;
      c.saturated = std::fabs(c.tau_nm) >= tau_max[i] - 1e-5;
      c.x3 = 0.0;
      c.disturbance_nm = 0.0;
      q_prev[i] = q;
      have_prev[i] = have_prev[i] || j.have_q;
      j = JointNow{};
    }
    metrics.add(rec);
    if (csv) {
      std::fprintf(csv, "%.3f", t);
      for (int i = 0; i < n; ++i) {
        const sim::JointCycle& c = rec.joint[i];
        std::fprintf(csv, ",%.7f,%.7f,%.5f,%.5f,%.5f,%.3f", c.q, c.q_des, c.qdot, c.qdot_des,
                     c.tau_nm, c.tau_sensor_nm);
      }
      std::fputc('\n', csv);
    }
  };

  const WalkResult w = walk(log_text, [&](const candump::Entry& e, std::string_view) {
    const CanFrame& f = e.frame;
    if (f.flags & (CanFrame::kFlagError | CanFrame::kFlagExtended | CanFrame::kFlagRemote |
                   CanFrame::kFlagFd)) {
      return;
    }
    const FrameKind k = classify(f.id);
    const int i = k.node - 1;
    switch (k.type) {
      case MessageType::kSync: {
        SyncMsg s;
        if (decode_sync(f, &s, format_of(f)) != DecodeResult::kOk) return;
        close_cycle();
        counter = s.counter;
        open = true;
        return;
      }
      case MessageType::kSensor: {
        if (i >= n) return;
        SensorMsg s;
        if (decode_sensor(f, k.node, &s, format_of(f)) != DecodeResult::kOk) {
          ++res.counts[i].invalid;
          return;
        }
        // Only the sample answering the open cycle is this cycle's.
        if (!open || s.cycle != cycle_byte(counter) || now[i].have_q) return;
        ++res.counts[i].sensor;
        now[i].have_q = true;
        now[i].q = s.position_rad;
        now[i].tau_f = s.joint_torque_nm;
        return;
      }
      case MessageType::kCommand: {
        if (i >= n) return;
        CommandMsg c;
        if (decode_command(f, k.node, &c, format_of(f)) != DecodeResult::kOk) {
          ++res.counts[i].invalid;
          return;
        }
        if (!open || c.cycle != cycle_byte(counter) || now[i].have_tau) return;
        ++res.counts[i].command;
        now[i].have_tau = true;
        now[i].tau = c.torque_enable ? c.motor_torque_nm : 0.0;
        return;
      }
      default:
        return;
    }
  });
  if (w.ok) close_cycle();
  if (csv) {
    const bool good = std::fclose(csv) == 0;
    if (good && w.ok)
      std::rename((spec.csv_path + ".tmp").c_str(), spec.csv_path.c_str());
    else
      std::remove((spec.csv_path + ".tmp").c_str());
  }
  if (!w.ok) {
    res.ok = false;
    res.error = "line " + std::to_string(w.error.line) + ": " + w.error.message;
    return res;
  }
  res.metrics = metrics.finish();
  return res;
}

}  // namespace mrm::trace
