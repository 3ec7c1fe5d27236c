// SPDX-License-Identifier: Apache-2.0
// The sweep's progress: on a terminal one status line (done/total, elapsed,
// ETA, what each worker runs and how far it is), redrawn by draw(); elsewhere
// (a log, ctest) one line per finished run. Workers report from their own
// threads; every member is guarded by one mutex.
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <vector>

namespace mrm::lab {

class SweepProgress {
 public:
  // weight: each run's expected cost (any unit; the ETA is the remaining
  // weight at the rate measured so far).
  SweepProgress(size_t total, double total_weight, int workers, bool tty, bool quiet);
  void start(int worker, const std::string& label, double weight);
  void update(int worker, double fraction);  // of the worker's current run
  void finish(int worker, const std::string& summary);
  void draw();   // terminal: redraw the status line
  void clear();  // terminal: erase it
  bool done() const;

 private:
  struct Slot {
    std::string label;
    double weight = 0, fraction = 0;
    bool busy = false;
  };
  mutable std::mutex mu_;
  size_t total_, done_ = 0;
  double total_weight_, done_weight_ = 0;
  std::vector<Slot> slots_;
  bool tty_, quiet_;
  std::chrono::steady_clock::time_point t0_;
};

std::string format_duration(double seconds);  // "1m05s", "42s"

}  // namespace mrm::lab
