// SPDX-License-Identifier: Apache-2.0
#include "arm_ports/arm_ports.h"

#include <sstream>

namespace mrm::config {

bool open_arm_ports(const arm::ArmConfig& bench, const std::string& can, SocketCanOptions options,
                    ArmPorts* out, std::string* error) {
  *out = ArmPorts{};
  std::vector<std::string> names;
  std::stringstream ss(can);
  for (std::string n; std::getline(ss, n, ',');) names.push_back(n);
  const std::vector<arm::BusSegment>& buses = bench.bus.buses;
  if (names.empty()) {
    for (const arm::BusSegment& b : buses) names.push_back(b.interface);
    if (names.empty()) {
      *error = "no CAN interface: give --can (the bench names none in bus.buses)";
      return false;
    }
  }
  const size_t want = buses.empty() ? 1 : buses.size();
  if (names.size() != want) {
    *error = "--can " + can + ": " + std::to_string(names.size()) + " interface(s) for " +
             bench.source + ", which has " + std::to_string(want) +
             " bus(es): name one per bus, in the order of bus.buses";
    return false;
  }
  if (names.size() > static_cast<size_t>(MultiCanPort::kMaxBuses)) {
    *error = "at most " + std::to_string(MultiCanPort::kMaxBuses) + " buses";
    return false;
  }
  options.fd_frames = bench.bus.format == wire::BusFormat::kFd;
  for (const std::string& n : names) {
    if (n.empty()) {
      *error = "--can " + can + ": an empty interface name";
      return false;
    }
    auto p = SocketCanPort::open(n.c_str(), options, error);
    if (!p) return false;
    out->sockets.push_back(std::move(p));
  }
  out->interfaces = names;
  if (out->sockets.size() == 1) {
    out->port = out->sockets[0].get();
    return true;
  }
  int8_t node_bus[MultiCanPort::kMaxNode + 1];
  for (int8_t& b : node_bus) b = -1;
  for (size_t i = 0; i < buses.size(); ++i) {
    for (int j : buses[i].joints) node_bus[j] = static_cast<int8_t>(i);
  }
  CanPort* ports[MultiCanPort::kMaxBuses];
  int fds[MultiCanPort::kMaxBuses];
  for (size_t i = 0; i < out->sockets.size(); ++i) {
    ports[i] = out->sockets[i].get();
    fds[i] = out->sockets[i]->fd();
  }
  out->multi =
      std::make_unique<MultiCanPort>(ports, fds, static_cast<int>(out->sockets.size()), node_bus);
  out->port = out->multi.get();
  return true;
}

}  // namespace mrm::config
