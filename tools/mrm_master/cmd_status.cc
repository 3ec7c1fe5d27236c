// SPDX-License-Identifier: Apache-2.0
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

#include "firmware/protocol/wire_format.h"
#include "hal/monotonic_clock.h"
#include "hal/stop_signals.h"
#include "master/bus_master.h"
#include "master/status_view.h"
#include "tools/mrm_master/commands.h"
#include "tools/mrm_master/open_port.h"

namespace mrm::master {

namespace {

std::atomic<bool>& g_stop = mrm::stop_flag();

// Nodes the view shows running: NMT operational, the drive enabled, no fault.
int running_nodes(const BusMaster& view) {
  int count = 0;
  for (int id = 1; id <= kMaxNodes; ++id) {
    const NodeState& n = view.node(id);
    if (n.seen && n.heartbeat && n.nmt == mrm::NmtState::kOperational && n.have_status &&
        n.drive.state == mrm::DriveState::kOperationEnabled &&
        n.drive.fault == mrm::FaultCode::kNone)
      ++count;
  }
  return count;
}

}  // namespace

int cmd_status(const StatusArgs& a) {
  auto port = open_port(a.iface, a.fd);
  if (!port) return 3;
  mrm::install_stop_handlers();
  MasterOptions mo;
  mo.nodes = 0;  // an observer: every node that speaks is shown
  mo.format = a.fd ? mrm::wire::BusFormat::kFd : mrm::wire::BusFormat::kClassic;
  BusMaster view(mo, nullptr, nullptr);
  mrm::MonotonicClock clock;
  const bool tty = a.watch && isatty(STDOUT_FILENO);
  int64_t next_draw = clock.hrt_now_ns() + 500'000'000;
  const int64_t until = clock.hrt_now_ns() + static_cast<int64_t>(a.seconds * 1e9);
  while (!g_stop.load() && (a.watch || clock.hrt_now_ns() < until)) {
    mrm::RxFrame rx;
    if (port->hrt_receive(&rx, 50'000'000) == mrm::CanRxResult::kFrame) {
      view.hrt_on_frame(rx.frame, clock.hrt_now_ns());
      if (a.until_running > 0 && running_nodes(view) >= a.until_running) break;
    }
    if (a.watch && clock.hrt_now_ns() >= next_draw) {
      if (tty) std::fputs("\033[H\033[2J", stdout);
      print_node_table(view, clock.hrt_now_ns(), stdout);
      std::fflush(stdout);
      next_draw += 500'000'000;
    }
  }
  if (!a.watch) print_node_table(view, clock.hrt_now_ns(), stdout);
  if (mrm::stop_signal() != 0) return mrm::stop_exit_status();
  if (a.until_running > 0 && running_nodes(view) < a.until_running) {
    std::fprintf(stderr, "mrm-master status: %d of %d node(s) running on %s within %.1f s\n",
                 running_nodes(view), a.until_running, a.iface.c_str(), a.seconds);
    return 5;
  }
  for (int id = 1; id <= kMaxNodes; ++id) {
    if (view.node(id).seen) return 0;
  }
  std::fprintf(stderr, "mrm-master status: no node sent anything on %s within %.1f s\n",
               a.iface.c_str(), a.seconds);
  return 4;
}

}  // namespace mrm::master
