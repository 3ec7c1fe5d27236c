// Writes the time series of a run: t, then per joint j q, q_des, qdot,
// qdot_des, tau, tau_f, x3, dist. Written to "<path>.tmp" and renamed on
// close(), so a failed or interrupted run never leaves a half-written file.
#pragma once

#include <cstdio>
#include <string>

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
  void write(const CycleRecord& r);
  // Flushes, checks for write errors and renames into place.
  bool close(std::string* error);
  static std::string header(int joints);

 private:
  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
  char buf_[1 << 16];
  size_t used_ = 0;
  void flush_buffer();
};

}  // namespace mrm::sim
