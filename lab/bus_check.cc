// SPDX-License-Identifier: Apache-2.0
#include "lab/bus_check.h"

#include <cstdio>
#include <sstream>

#include "trace/busload.h"

namespace mrm::lab {

bool bench_interfaces(const sim::BenchConfig& bench, const std::string& arg,
                      std::vector<std::string>* ifaces, std::string* error) {
  ifaces->clear();
  std::stringstream ss(arg);
  for (std::string name; std::getline(ss, name, ',');) {
    if (name.empty()) {
      *error = "--bus " + arg + ": an empty interface name";
      return false;
    }
    ifaces->push_back(name);
  }
  const size_t want = bench.bus.buses.empty() ? 1 : bench.bus.buses.size();
  if (ifaces->size() != want) {
    *error =
        "--bus " + arg + ": " + std::to_string(ifaces->size()) + " interface(s) for " +
        bench.source + ", which has " + std::to_string(want) + " bus(es)" +
        (want > 1 ? " (bus.buses): name one per bus, in that order, e.g. --bus vcan0,vcan1" : "");
    return false;
  }
  return true;
}

bool bus_load_allowed(const sim::BenchConfig& bench, const std::string& config_path,
                      const std::vector<std::string>& ifaces, Overload policy) {
  const trace::BenchBusPlan p = trace::plan_bench_bus(bench);
  if (p.fits) return true;
  const bool fd = p.format == wire::BusFormat::kFd;
  for (size_t i = 0; i < p.buses.size(); ++i) {
    const trace::BusLoadRow& b = p.buses[i];
    if (b.fits) continue;
    std::fprintf(stderr,
                 "mrm-lab: %s: %s: %s: %d joints load it %.1f%% as %s frames at %.0f / %.0f "
                 "bit/s, above bus.load_limit %.0f%% (at most %d joints per bus; mrm-trace "
                 "busload --config %s)\n",
                 policy == Overload::kRefuse ? "refused" : "WARNING", config_path.c_str(),
                 i < ifaces.size() ? ifaces[i].c_str() : "bus", b.joints,
                 100.0 * (fd ? b.fd.load : b.classic.load), fd ? "CAN FD" : "classic",
                 p.rates.nominal_bps, p.rates.fd_data_bps, 100.0 * p.limit,
                 fd ? p.max_fd : p.max_classic, config_path.c_str());
  }
  if (policy == Overload::kRefuse) {
    std::fprintf(stderr,
                 "mrm-lab: the bench does not fit the real bus it names; --overload warn runs "
                 "it anyway (a vcan has no bit rate)\n");
    return false;
  }
  return true;
}

}  // namespace mrm::lab
