// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_master/run_stats.h"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace mrm::master {

namespace {

nlohmann::json node_json(const NodeState& n) {
  nlohmann::json j = {{"seen", n.seen},
                      {"nmt", n.heartbeat ? mrm::to_string(n.nmt) : "none"},
                      {"drive_state", mrm::to_string(n.drive.state)},
                      {"fault", mrm::to_string(n.drive.fault)},
                      {"lost", n.lost},
                      {"heartbeats", n.heartbeats},
                      {"commands", n.commands},
                      {"emcys", n.emcys},
                      {"bad_frames", n.bad_frames}};
  if (n.have_emcy) {
    j["last_emcy"] = {{"code", n.last_emcy.error_code},
                      {"fault", mrm::to_string(n.last_emcy.fault)},
                      {"cycle", n.last_emcy.cycle},
                      {"detail", n.last_emcy.detail}};
  }
  return j;
}

}  // namespace

bool write_stats(const std::string& path, const BusMaster& m, const MasterStats& s,
                 const LoopOptions& lo, bool realtime, const char* end) {
  nlohmann::json nodes = nlohmann::json::object();
  for (int id = 1; id <= m.options().nodes; ++id) nodes[std::to_string(id)] = node_json(m.node(id));
  const mrm::runtime::LoopStats& l = s.loop;
  nlohmann::json j = {{"mode", realtime ? "realtime" : "lockstep"},
                      {"end", end},
                      {"phase", to_string(m.phase())},
                      {"halt_node", m.halt_node()},
                      {"nodes", nodes}};
  mrm::master::for_each_counter(s, [&j](const mrm::CounterInfo& k, uint64_t v) { j[k.name] = v; });
  if (realtime) {
    j["timing"] = {{"period_us", lo.period_ns / 1e3},
                   {"cycles", l.cycles},
                   {"overruns", l.overruns},
                   {"missed_cycles", l.missed_cycles},
                   {"wake_us",
                    {{"p50", l.wake.hrt_percentile_us(0.5)},
                     {"p99", l.wake.hrt_percentile_us(0.99)},
                     {"p999", l.wake.hrt_percentile_us(0.999)},
                     {"max", l.wake.max_ns / 1e3},
                     {"mean", l.wake.mean_us()},
                     {"overflow", l.wake.overflow}}},
                   {"busy_max_us", l.busy.max_ns / 1e3}};
  }
  std::ofstream f(path + ".tmp");
  f << j.dump(2) << "\n";
  f.close();
  return f.good() && std::rename((path + ".tmp").c_str(), path.c_str()) == 0;
}

}  // namespace mrm::master
