// SPDX-License-Identifier: Apache-2.0
#include "master/status_view.h"

#include "firmware/interaction/contact_monitor.h"

namespace mrm::master {

void print_node_table(const BusMaster& m, int64_t now, FILE* out) {
  std::fprintf(out, "%-4s %-16s %-20s %-20s %6s %6s %7s %5s %8s %8s  %-30s %s\n", "node", "nmt",
               "drive", "fault", "missed", "rej", "wake99", "emcy", "commands", "age_ms",
               "last contact", "last emcy");
  for (int id = 1; id <= kMaxNodes; ++id) {
    const NodeState& n = m.node(id);
    if (!n.seen && id > m.options().nodes) continue;
    char emcy[80] = "-";
    if (n.have_emcy) {
      std::snprintf(emcy, sizeof emcy, "0x%04X %s cycle %u detail %u", n.last_emcy.error_code,
                    to_string(n.last_emcy.fault), n.last_emcy.cycle, n.last_emcy.detail);
    }
    // The joint's last contact episode (CONTACT): class, open or ended, peak.
    char contact[48] = "-";
    if (n.have_contact) {
      const ContactMsg& c = n.last_contact;
      std::snprintf(contact, sizeof contact, "#%u %s %s peak %.2f Nm", c.episode,
                    to_string(static_cast<interaction::ContactClass>(c.klass)),
                    c.active ? "open" : "ended", c.peak_torque_nm);
    }
    char age[24] = "never";
    if (n.seen)
      std::snprintf(age, sizeof age, "%lld", (long long)((now - n.last_frame_ns) / 1000000));
    std::fprintf(out, "%-4d %-16s %-20s %-20s %6u %6u %7u %5llu %8llu %8s  %-30s %s%s\n", id,
                 n.heartbeat ? to_string(n.nmt) : "-",
                 n.have_status ? to_string(n.drive.state) : "-",
                 n.have_status ? to_string(n.drive.fault) : "-", n.drive.missed_cycles,
                 n.drive.rejected_frames, n.timing.wake_latency_p99_us, (unsigned long long)n.emcys,
                 (unsigned long long)n.commands, age, contact, emcy, n.lost ? "  LOST" : "");
  }
}

std::string describe(const MasterEvent& e) {
  char buf[160];
  switch (e.kind) {
    case MasterEvent::kBooted:
      std::snprintf(buf, sizeof buf, "node %u: heartbeat (%s)", e.node,
                    to_string(static_cast<NmtState>(e.a)));
      break;
    case MasterEvent::kStartSent:
      std::snprintf(buf, sizeof buf, "node %u: NMT start (cycle %u)", e.node, e.cycle);
      break;
    case MasterEvent::kOperational:
      std::snprintf(buf, sizeof buf, "node %u: operational", e.node);
      break;
    case MasterEvent::kArmOperational:
      std::snprintf(buf, sizeof buf, "arm operational: every node started (cycle %u)", e.cycle);
      break;
    case MasterEvent::kLost:
      std::snprintf(buf, sizeof buf, "node %u: LOST (no frame for %u ms, cycle %u)", e.node,
                    e.detail, e.cycle);
      break;
    case MasterEvent::kRebooted:
      std::snprintf(buf, sizeof buf, "node %u: LOST (boot-up heartbeat during operation)", e.node);
      break;
    case MasterEvent::kEmcy:
      std::snprintf(buf, sizeof buf, "node %u: EMCY 0x%04X %s (%s) detail %u (cycle %u)", e.node,
                    e.code, to_string(static_cast<EmcyCode>(e.code)),
                    to_string(static_cast<FaultCode>(e.a)), e.detail, e.cycle);
      break;
    case MasterEvent::kStartTimeout:
      std::snprintf(buf, sizeof buf, "node %u: not operational after its NMT start", e.node);
      break;
    case MasterEvent::kDuplicate:
      std::snprintf(buf, sizeof buf,
                    "node %u: two COMMANDs per SYNC in %u cycles in a row: two nodes have id %u "
                    "(cycle %u)",
                    e.node, e.detail, e.node, e.cycle);
      break;
    case MasterEvent::kPolicy:
      std::snprintf(buf, sizeof buf, "policy %s (cause: node %u, cycle %u)",
                    to_string(static_cast<Policy>(e.a)), e.node, e.cycle);
      break;
  }
  return buf;
}

}  // namespace mrm::master
