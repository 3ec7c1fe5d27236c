// SPDX-License-Identifier: Apache-2.0
// The bridge's other source of frames: a candump log instead of the buses
// (BridgeSpec::replay_path). Its frames go through the same queue, decoding
// and serving as the live ones, stamped with the log's times, as fast as the
// server thread takes them: the queue is never overrun (the replay waits),
// so a replay drops nothing and its cost per frame can be counted.
#include <chrono>
#include <map>
#include <thread>

#include "bridge/bus_bridge.h"
#include "trace/trace_input.h"

namespace mrm::bridge {

bool BusBridge::load_replay(std::string* error) {
  std::string text;
  if (!trace::read_input(spec_.replay_path, &text, error)) return false;
  std::map<std::string, uint8_t> bus_of;
  const trace::WalkResult w = trace::walk(text, [&](const candump::Entry& e, std::string_view) {
    const auto it = bus_of.emplace(e.iface, static_cast<uint8_t>(ifaces_.size())).first;
    if (it->second == ifaces_.size()) ifaces_.push_back(e.iface);
    replay_.push_back({{e.frame, e.timestamp_ns()}, it->second});
  });
  if (!w.ok) {
    *error = spec_.replay_path + ":" + std::to_string(w.error.line) + ": " + w.error.message;
    return false;
  }
  if (replay_.empty()) {
    *error = spec_.replay_path + ": no CAN frames in it (not a candump log?)";
    return false;
  }
  return true;
}

// Waits for the clients, then hands the frames over in bursts; wakes the
// server at least every 100 ms throughout, as read_loop() does.
void BusBridge::replay_loop() {
  constexpr size_t kBurst = 256;
  size_t next = 0;
  while (!stop_reader_) {
    if (replay_go_ && next < replay_.size()) {
      std::unique_lock<std::mutex> lock(mu_);
      if (queue_.size() + kBurst <= kQueueFrames) {
        const size_t end = std::min(replay_.size(), next + kBurst);
        queue_.insert(queue_.end(), replay_.begin() + static_cast<std::ptrdiff_t>(next),
                      replay_.begin() + static_cast<std::ptrdiff_t>(end));
        next = end;
        lock.unlock();
        server_.wake();
        if (next == replay_.size()) replay_done_ = true;
        continue;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(next < replay_.size() ? 1 : 100));
    server_.wake();
  }
}

}  // namespace mrm::bridge
