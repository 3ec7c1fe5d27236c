// SPDX-License-Identifier: Apache-2.0
#include "runtime/telemetry.h"

#include <cerrno>
#include <chrono>
#include <cstring>

namespace mrm::runtime {

TelemetrySample hrt_make_sample(const module::JointModule& m, uint64_t loop_cycle) noexcept {
  const control::ControlOutput& o = m.last_output();
  TelemetrySample s;
  s.cycle = m.sync_cycle();
  s.t = m.time_s();
  s.q = m.last_sample().q_rad;
  s.tau_f = m.last_sample().tau_sensor_nm;
  s.tau_cmd = m.last_torque_nm();
  s.x1 = o.x1;
  s.x2 = o.x2;
  s.x3 = o.x3;
  s.s = o.s;
  s.state = static_cast<uint8_t>(m.drive_state());
  s.fault = static_cast<uint8_t>(m.fault());
  s.held_cycles = m.counters().held_cycles;
  s.loop_cycle = loop_cycle;
  return s;
}

bool TelemetryLogger::start(const std::string& path, std::string* error) {
  path_ = path;
  f_ = std::fopen((path + ".tmp").c_str(), "wb");
  if (!f_) {
    *error = "cannot create " + path + ".tmp: " + std::strerror(errno);
    return false;
  }
  std::fputs(
      "cycle,t,q_meas,tau_f_meas,tau_cmd,x1,x2,x3,s,drive_state,fault,held_cycles,loop_cycle\n",
      f_);
  thread_ = std::thread([this] { run(); });
  return true;
}

namespace {
void write_row(std::FILE* f, const TelemetrySample& s) {
  std::fprintf(f, "%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%u,%u,%llu,%llu\n", s.cycle,
               s.t, s.q, s.tau_f, s.tau_cmd, s.x1, s.x2, s.x3, s.s, s.state, s.fault,
               (unsigned long long)s.held_cycles, (unsigned long long)s.loop_cycle);
}
}  // namespace

void TelemetryLogger::run() {
  TelemetrySample s;
  for (;;) {
    bool any = false;
    while (ring_.hrt_pop(&s)) {
      any = true;
      write_row(f_, s);
      ++written_;
    }
    if (!any) {
      if (stop_.load(std::memory_order_acquire)) {
        if (!ring_.hrt_pop(&s)) break;
        // one more came in: write it and go on draining
        write_row(f_, s);
        ++written_;
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

bool TelemetryLogger::stop(std::string* error) {
  if (!f_) return true;
  stop_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  const bool ok = std::ferror(f_) == 0;
  std::fclose(f_);
  f_ = nullptr;
  if (!ok || std::rename((path_ + ".tmp").c_str(), path_.c_str()) != 0) {
    *error = "cannot write " + path_;
    return false;
  }
  return true;
}

}  // namespace mrm::runtime
