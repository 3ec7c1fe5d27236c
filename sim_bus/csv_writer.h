// SPDX-License-Identifier: Apache-2.0
// Writes the time series of a run: t, then per joint j q, q_des, qdot,
// qdot_des, tau, tau_f, x3, dist. Written to "<path>.tmp" and renamed on
// close(), so a failed or interrupted run never leaves a half-written file.
// Formatting (std::to_chars, shortest round trip) runs on a writer thread fed
// by a lock-free ring, so the simulation thread only copies each record; the
// simulation waits when the ring is full: no sample is ever dropped.
#pragma once

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "firmware/util/spsc_ring.h"
#include "sim_bus/cycle_record.h"

namespace mrm::sim {

class CsvWriter {
 public:
  CsvWriter() = default;
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  // False with *error set when the file cannot be created.
  bool open(const std::string& path, int joints, std::string* error);
  // HARD-REAL-TIME: a copy into the ring (a full ring: yields until the writer drained it).
  void hrt_write(const CycleRecord& r) noexcept;
  // Drains, checks for write errors and renames into place.
  bool close(std::string* error);
  static std::string header(int joints);
  // One CSV row of r, appended at out (at least row_capacity(n) bytes); returns the end.
  static char* format_row(const CycleRecord& r, char* out);
  static size_t row_capacity(int joints) { return 32 * (1 + 8 * static_cast<size_t>(joints)); }

 private:
  using Ring = SpscRing<CycleRecord, 4096>;
  void run();
  void stop_thread();
  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
  std::unique_ptr<Ring> ring_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace mrm::sim
