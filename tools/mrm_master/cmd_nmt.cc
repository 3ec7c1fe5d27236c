// SPDX-License-Identifier: Apache-2.0
#include <cstdio>

#include "firmware/protocol/codec.h"
#include "firmware/protocol/wire_format.h"
#include "tools/mrm_master/commands.h"
#include "tools/mrm_master/open_port.h"

namespace mrm::master {

int cmd_nmt(const NmtArgs& a) {
  const mrm::NmtCommand c = a.what == "start"   ? mrm::NmtCommand::kStart
                            : a.what == "stop"  ? mrm::NmtCommand::kStop
                            : a.what == "preop" ? mrm::NmtCommand::kEnterPreOperational
                                                : mrm::NmtCommand::kResetNode;
  auto port = open_port(a.iface, a.fd);
  if (!port) return 3;
  mrm::CanFrame f;
  mrm::encode_nmt(mrm::NmtMsg{c, static_cast<uint8_t>(a.node)}, &f,
                  a.fd ? mrm::wire::BusFormat::kFd : mrm::wire::BusFormat::kClassic);
  if (port->hrt_send(f) != mrm::CanTxResult::kOk) {
    std::fprintf(stderr, "mrm-master nmt: %s refused the frame\n", a.iface.c_str());
    return 3;
  }
  return 0;
}

}  // namespace mrm::master
