// SPDX-License-Identifier: Apache-2.0
#include "sweep/sweep_progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>

namespace mrm::lab {

std::string format_duration(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char b[32];
  if (s >= 60) {
    std::snprintf(b, sizeof b, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(b, sizeof b, "%lds", s);
  }
  return b;
}

SweepProgress::SweepProgress(size_t total, double total_weight, int workers, bool tty, bool quiet)
    : total_(total),
      total_weight_(total_weight),
      slots_(static_cast<size_t>(workers)),
      tty_(tty && !quiet),
      quiet_(quiet),
      t0_(std::chrono::steady_clock::now()) {}

void SweepProgress::start(int worker, const std::string& label, double weight) {
  std::lock_guard<std::mutex> lock(mu_);
  slots_[worker] = Slot{label, weight, 0.0, true};
}

void SweepProgress::update(int worker, double fraction) {
  std::lock_guard<std::mutex> lock(mu_);
  slots_[worker].fraction = fraction;
}

void SweepProgress::finish(int worker, const std::string& summary) {
  std::lock_guard<std::mutex> lock(mu_);
  Slot& s = slots_[worker];
  done_weight_ += s.weight;
  s.busy = false;
  ++done_;
  if (!tty_ && !quiet_) {
    std::fprintf(stderr, "  [%3zu/%zu] %s\n", done_, total_, summary.c_str());
  }
}

bool SweepProgress::done() const {
  std::lock_guard<std::mutex> lock(mu_);
  return done_ == total_;
}

void SweepProgress::draw() {
  if (!tty_) return;
  std::lock_guard<std::mutex> lock(mu_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  double progressed = done_weight_;
  for (const Slot& s : slots_) {
    if (s.busy) progressed += s.weight * s.fraction;
  }
  std::string eta = "?";
  if (progressed > 0 && elapsed > 1.0) {
    eta = format_duration(elapsed * (total_weight_ - progressed) / progressed);
  }
  char head[128];
  std::snprintf(head, sizeof head, "[%zu/%zu] %s elapsed, ETA %s", done_, total_,
                format_duration(elapsed).c_str(), eta.c_str());
  std::string line = head;
  for (const Slot& s : slots_) {
    if (!s.busy) continue;
    char item[160];
    std::snprintf(item, sizeof item, " | %s %3.0f%%", s.label.c_str(), 100.0 * s.fraction);
    line += item;
  }
  winsize ws{};
  const size_t width =
      ioctl(fileno(stderr), TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 ? ws.ws_col - 1 : 119;
  if (line.size() > width) line.resize(width);  // one line: a wrapped one cannot be redrawn
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
}

void SweepProgress::clear() {
  if (!tty_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace mrm::lab
