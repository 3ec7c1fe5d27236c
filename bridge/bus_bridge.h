// SPDX-License-Identifier: Apache-2.0
// The live bridge: listens on the arm's bus(es) (it sends nothing; the joints
// do not know it is there), decodes every frame (trace/wire_json.h: the same
// channels as `mrm-trace export --mcap`) and serves them to Foxglove clients
// (foxglove_server.h). A reader thread takes the frames off the sockets into a
// bounded queue (full: dropped and counted); the server thread decodes and
// publishes. Channel /bridge/status says twice a second what the bridge sees:
// the frames, the refusals and every drop counter, the clients, whether the
// bus is quiet and which joints are silent. It stays up through both.
//
// Off the real-time path: allocates, locks, does I/O.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "arm_config/arm_config.h"
#include "arm_ports/arm_ports.h"
#include "bridge/foxglove_server.h"
#include "trace/frame_decoder.h"
#include "trace/shadow_joints.h"

namespace mrm::mcap {
class Writer;
}

namespace mrm::bridge {

struct BridgeSpec {
  const arm::ArmConfig* arm = nullptr;
  std::string can;              // "" = the arm's own interfaces; "vcan0,vcan1" one per bus
  std::string host;             // "" = every IPv4 address
  int port = 8765;              // 0 = any free port
  double silent_after_s = 0.5;  // a joint (the bus) without a frame this long is silent (quiet)
  double status_period_s = 0.5;
  // With a situation: each joint's firmware re-run on the frames
  // (trace/shadow_joints.h), its tracking error and ESO on /joint<N>/shadow.
  const arm::Situation* situation = nullptr;
  control::ControllerKind controller = control::ControllerKind::kAdrc;
  // Record every message the bridge publishes (to every channel, whether
  // subscribed or not) into this MCAP file ("" = none), as the export does.
  std::string mcap_path;
};

struct BridgeCounters {
  uint64_t frames = 0, decoded = 0, queue_drops = 0, kernel_drops = 0;
  std::map<std::string, uint64_t> refused;  // frames not decoded, by reason
};

class BusBridge {
 public:
  static constexpr size_t kQueueFrames = 1u << 16;

  BusBridge();
  ~BusBridge();
  bool start(const BridgeSpec& spec, std::string* error);
  int port() const { return server_.port(); }
  // Serves until *stop is set (a signal handler may set it).
  void run(const std::atomic<bool>* stop);
  // After run(): closes the recording (renames it into place).
  bool close_recording(std::string* error);

  BridgeCounters counters() const;
  const ServerCounters& server_counters() const { return server_.counters(); }
  // Every drop of a message the bridge should have delivered.
  uint64_t drops() const;
  std::string status_json() const;  // what /bridge/status publishes

 private:
  struct Pending {
    RxFrame rx;
    uint8_t bus;
  };
  void read_loop();
  void drain();
  void handle(const Pending& p);
  void publish_status(int64_t now_ns);
  void emit(uint32_t channel, uint64_t t, const std::string& json);  // to clients and recording

  BridgeSpec spec_;
  config::ArmPorts ports_;
  FoxgloveServer server_;
  std::thread reader_;
  std::atomic<bool> stop_reader_{false};
  mutable std::mutex mu_;  // guards queue_ and queue_drops_
  std::vector<Pending> queue_;
  uint64_t queue_drops_ = 0;

  trace::FrameDecoder decoder_{nullptr};
  BridgeCounters counters_;
  uint32_t raw_channel_ = 0, status_channel_ = 0;
  std::map<std::pair<int, uint8_t>, uint32_t> channel_of_;  // (wire kind, node) -> channel
  std::unique_ptr<trace::ShadowJoints> shadow_;
  std::vector<uint32_t> shadow_channel_;  // per node
  std::vector<trace::ShadowJoints::Message> shadow_out_;
  std::unique_ptr<mcap::Writer> mcap_;
  std::vector<uint16_t> mcap_channel_;  // per bridge channel id
  std::vector<int64_t> last_seen_ns_;   // per node 0..63, steady clock
  std::vector<bool> silent_;
  int64_t last_frame_ns_ = 0, started_ns_ = 0, next_status_ns_ = 0;
  bool quiet_ = false;
  uint64_t quiet_periods_ = 0, silent_events_ = 0;
};

}  // namespace mrm::bridge
