// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/csv_writer.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <vector>

#include "sim_bus/shortest_double.h"

namespace mrm::sim {

CsvWriter::~CsvWriter() {
  stop_thread();
  if (f_) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

std::string CsvWriter::header(int joints) {
  std::string h = "t";
  static const char* const kCols[] = {"q",   "q_des", "qdot", "qdot_des",
                                      "tau", "tau_f", "x3",   "dist"};
  for (int j = 1; j <= joints; ++j) {
    for (const char* c : kCols) h += "," + std::string(c) + std::to_string(j);
  }
  return h + "\n";
}

bool CsvWriter::open(const std::string& path, int joints, std::string* error) {
  path_ = path;
  tmp_ = path + ".tmp";
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    *error = "cannot create " + tmp_ + ": " + std::strerror(errno);
    return false;
  }
  std::fputs(header(joints).c_str(), f_);
  ring_ = std::make_unique<Ring>();
  stop_.store(false);
  thread_ = std::thread([this] { run(); });
  return true;
}

char* CsvWriter::format_row(const CycleRecord& r, char* out) {
  // Shortest round-trip representation: exact; std::to_chars's text, written
  // at half its cost (shortest_double.h).
  auto put = [&out](double v, char sep) {
    out = write_shortest(out, v);
    *out++ = sep;
  };
  put(r.t, ',');
  for (int i = 0; i < r.n; ++i) {
    const JointCycle& j = r.joint[i];
    const bool last = (i == r.n - 1);
    put(j.q, ',');
    put(j.q_des, ',');
    put(j.qdot, ',');
    put(j.qdot_des, ',');
    put(j.tau_nm, ',');
    put(j.tau_sensor_nm, ',');
    put(j.x3, ',');
    put(j.disturbance_nm, last ? '\n' : ',');
  }
  return out;
}

void CsvWriter::hrt_write(const CycleRecord& r) noexcept {
  while (ring_->full()) std::this_thread::yield();  // never drop a sample
  ring_->hrt_push(r);
}

void CsvWriter::run() {
  std::vector<char> buf(1 << 17);
  size_t used = 0;
  CycleRecord r;
  // Every row goes through here: flush first when the widest row might not fit.
  auto append = [&] {
    if (used + row_capacity(r.n) > buf.size()) {
      std::fwrite(buf.data(), 1, used, f_);
      used = 0;
    }
    used = static_cast<size_t>(format_row(r, buf.data() + used) - buf.data());
  };
  for (;;) {
    // Read before draining: close() sets it after the last hrt_write(), so once it
    // is seen, this drain takes everything that will ever be written.
    const bool stopping = stop_.load(std::memory_order_acquire);
    bool any = false;
    while (ring_->hrt_pop(&r)) {
      any = true;
      append();
    }
    if (stopping) break;
    if (!any) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (used) std::fwrite(buf.data(), 1, used, f_);
}

void CsvWriter::stop_thread() {
  if (thread_.joinable()) {
    stop_.store(true, std::memory_order_release);
    thread_.join();
  }
}

bool CsvWriter::close(std::string* error) {
  if (!f_) return true;
  stop_thread();
  const bool ok = std::ferror(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) {
    *error = "write error on " + tmp_;
    std::remove(tmp_.c_str());
    return false;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    *error = "cannot rename " + tmp_ + " to " + path_ + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace mrm::sim
