// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the joint module's frame state machine
// (JointModule::hrt_handle_frame and its lock-step cycle) on sequences of
// frames. The input is a program of operations, each an opcode byte and its
// arguments: a SYNC (the next counter, or one the input picks), a valid
// SENSOR of this joint for the open cycle (angle and torque from the input,
// the alive counter in sequence or not), the same with one bit flipped, an
// NMT command, any frame at all (id, flags, length, bytes), or running the
// cycle. Beyond "no crash, no UB", after every operation:
//   - every frame the module sent is a frame of its own that decodes;
//   - never a torque without a valid SENSOR: an enabled COMMAND only after a
//     SENSOR frame of this joint that decoded (format, id, length, CRC,
//     fields) since the last boot or NMT reset, and never above the torque
//     limit;
//   - a fault latches: once the module is faulted, nothing enables the
//     amplifier until an NMT reset-node or reset-communication reaches it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench_config/bench_loader.h"
#include "firmware/module/joint_module.h"
#include "firmware/protocol/codec.h"
#include "firmware/protocol/e2e.h"
#include "sim_bus/lockstep_runner.h"
#include "tests/support/capture_port.h"

namespace {

using namespace mrm;  // NOLINT: a harness

module::JointModuleConfig g_cfg;

void fail(const char* what) {
  std::fprintf(stderr, "fuzz_module: invariant broken: %s\n", what);
  std::abort();
}

struct Reader {
  const uint8_t* p;
  size_t n;
  bool more() const { return n > 0; }
  uint8_t u8() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  uint32_t u32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(u8()) << (8 * i);
    return v;
  }
};

// What the harness knows of the module's inputs and requires of its outputs.
struct Oracle {
  bool valid_sensor_since_reset = false;  // a SENSOR of this joint that decoded
  bool latched = false;                   // faulted, no reset since
  size_t checked = 0;                     // port frames already checked

  void on_input(const CanFrame& f, uint8_t node) {
    SensorMsg s;
    if (decode_sensor(f, node, &s, g_cfg.format) == DecodeResult::kOk) {
      valid_sensor_since_reset = true;
    }
    NmtMsg m;
    if (decode_nmt(f, &m, g_cfg.format) == DecodeResult::kOk && nmt_addresses(m, node) &&
        (m.command == NmtCommand::kResetNode || m.command == NmtCommand::kResetCommunication)) {
      valid_sensor_since_reset = false;
      latched = false;
    }
  }

  void after(const module::JointModule& j, const test::CapturePort& port) {
    for (; checked < port.frames.size(); ++checked) {
      const CanFrame& f = port.frames[checked];
      const FrameKind k = classify(f.id);
      if (k.node != j.node()) fail("a frame under another node's id");
      if (k.type == MessageType::kCommand) {
        CommandMsg c;
        if (decode_command(f, j.node(), &c, g_cfg.format) != DecodeResult::kOk) {
          fail("a COMMAND that does not decode");
        }
        if (c.torque_enable && !valid_sensor_since_reset) fail("torque without a valid SENSOR");
        if (c.torque_enable && latched) fail("amplifier enabled while a fault is latched");
        if (std::fabs(c.motor_torque_nm) > g_cfg.control.tau_max_nm + 1e-4) {
          fail("a torque above the limit");
        }
      } else if (k.type == MessageType::kUnknown || k.type == MessageType::kNmt ||
                 k.type == MessageType::kSync || k.type == MessageType::kSensor) {
        fail("a frame the module must not send");
      }
    }
    if (j.drive_state() == DriveState::kFault) latched = true;
  }
};

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  sim::BenchConfig bench;
  std::string error;
  if (!config::load_bench(MRM_SOURCE_DIR "/config/bench_2joint.yaml", &bench, &error)) {
    std::fprintf(stderr, "fuzz_module: %s\n", error.c_str());
    std::abort();
  }
  g_cfg = sim::joint_module_config(bench, bench.situations.at("delighting"), 0,
                                   control::ControllerKind::kAdrc);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in{data, size};
  test::CapturePort port;
  module::JointModule j(g_cfg, &port);
  Oracle oracle;
  j.boot();
  oracle.after(j, port);
  const uint8_t node = j.node();
  uint32_t sync = 0;
  AliveCounter sender;
  int ops = 0;
  const bool trace = std::getenv("FUZZ_MODULE_TRACE") != nullptr;
  while (in.more() && ops++ < 4096) {
    CanFrame f;
    bool frame = true;
    const uint8_t op = in.u8() % 8;
    switch (op) {
      case 0:  // the next SYNC
        encode_sync(SyncMsg{sync++}, &f, g_cfg.format);
        break;
      case 1:  // a SYNC of any counter
        sync = in.u32();
        encode_sync(SyncMsg{sync++}, &f, g_cfg.format);
        break;
      case 2:    // a valid SENSOR for the open cycle, the alive counter in sequence
      case 3: {  // the same with the alive counter from the input and a bit maybe flipped
        const bool own_alive = op == 3;
        SensorMsg s;
        const uint8_t lo = in.u8(), hi = in.u8();
        s.position_rad = static_cast<int16_t>(lo | hi << 8) * 1e-4;
        s.joint_torque_nm = static_cast<int8_t>(in.u8()) * 1e-2;
        s.cycle = cycle_byte(sync - 1);
        s.alive = own_alive ? (in.u8() & 0x0F) : sender.next();
        if (!written(encode_sensor(node, s, &f, g_cfg.format))) frame = false;
        const uint8_t flip = own_alive ? in.u8() : 0;
        if (frame && (flip & 0x80)) {
          const unsigned bit = flip % (8u * f.len);
          f.data[bit / 8] ^= static_cast<uint8_t>(1u << (bit % 8));
        }
        break;
      }
      case 4: {  // NMT
        NmtMsg m;
        const uint8_t c = in.u8() % 5;
        const NmtCommand cmds[] = {NmtCommand::kStart, NmtCommand::kStop,
                                   NmtCommand::kEnterPreOperational, NmtCommand::kResetNode,
                                   NmtCommand::kResetCommunication};
        m.command = cmds[c];
        m.node = (in.u8() & 1) ? node : 0;
        encode_nmt(m, &f, g_cfg.format);
        break;
      }
      case 5: {  // any frame
        const uint8_t lo = in.u8(), hi = in.u8();
        f.id = (lo | hi << 8) & 0x7FFu;
        f.flags = in.u8() & 0x1F;
        f.len = in.u8() % 65;
        for (uint8_t i = 0; i < f.len; ++i) f.data[i] = in.u8();
        break;
      }
      default:  // run the cycle if one is open
        frame = false;
        if (j.cycle_pending()) j.hrt_run_cycle();
        break;
    }
    if (frame) {
      oracle.on_input(f, node);
      j.hrt_handle_frame(f);
    }
    if (trace) {
      std::fprintf(stderr, "op %d %s id %03X len %u: nmt %s drive %s fault %s, sent %zu\n", op,
                   frame ? "frame" : "run", frame ? f.id : 0u, frame ? f.len : 0u,
                   to_string(j.nmt_state()), to_string(j.drive_state()), to_string(j.fault()),
                   port.frames.size());
    }
    oracle.after(j, port);
  }
  if (std::getenv("FUZZ_MODULE_VERBOSE")) {  // what an input exercised (the seeds)
    size_t enabled = 0;
    for (const CanFrame& f : port.of(MessageType::kCommand)) {
      CommandMsg c;
      enabled += decode_command(f, node, &c, g_cfg.format) == DecodeResult::kOk && c.torque_enable;
    }
    std::fprintf(stderr,
                 "fuzz_module: %d operations, %zu frames sent, %zu enabled COMMANDs, "
                 "%zu EMCY, fault %s\n",
                 ops, port.frames.size(), enabled, port.of(MessageType::kEmcy).size(),
                 to_string(j.fault()));
  }
  return 0;
}
