// SPDX-License-Identifier: Apache-2.0
#include "tools/mrm_master/open_port.h"

#include <cstdio>

namespace mrm::master {

std::unique_ptr<SocketCanPort> open_port(const std::string& iface, bool fd) {
  SocketCanOptions opts;
  opts.fd_frames = fd;          // CAN FD frames (bench bus.format fd, or --fd)
  opts.rcvbuf_bytes = 4 << 20;  // bursts are queued, drops counted (SO_RXQ_OVFL)
  std::string error;
  auto port = SocketCanPort::open(iface.c_str(), opts, &error);
  if (!port) std::fprintf(stderr, "mrm-master: %s\n", error.c_str());
  return port;
}

}  // namespace mrm::master
