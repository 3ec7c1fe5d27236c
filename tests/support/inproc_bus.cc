// SPDX-License-Identifier: Apache-2.0
#include "tests/support/inproc_bus.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

#include "hal/can_error.h"

namespace mrm {
namespace {

class InprocPort;

bool filter_match(const CanFilter& f, const CanFrame& frame) {
  const bool extended = frame.flags & CanFrame::kFlagExtended;
  return f.extended == extended && (frame.id & f.mask) == (f.id & f.mask);
}

bool frame_valid(const CanFrame& f) {
  if (f.flags & CanFrame::kFlagError) return f.len <= 8 && !(f.flags & CanFrame::kFlagFd);
  if (f.id > ((f.flags & CanFrame::kFlagExtended) ? 0x1FFFFFFFu : 0x7FFu)) return false;
  if (f.flags & CanFrame::kFlagFd) return f.len <= 64 && !(f.flags & CanFrame::kFlagRemote);
  return f.len <= 8;
}

}  // namespace

struct InprocBus::Core {
  explicit Core(Clock* clock) : clock(clock) {}
  std::mutex mutex;  // guards everything below and every port's state
  Clock* clock;
  std::vector<InprocPort*> ports;
  size_t drop_pending = 0;
  uint64_t sent = 0;
  uint64_t dropped = 0;

  InprocPort* find(const CanPort* port);
  void deliver(const CanFrame& frame, const InprocPort* sender);  // mutex held
};

namespace {

class InprocPort final : public CanPort {
 public:
  InprocPort(std::shared_ptr<InprocBus::Core> core, const InprocPortOptions& options)
      : core_(std::move(core)),
        error_frames_(options.error_frames),
        queue_(std::max<size_t>(options.queue_capacity, 1)) {}

  ~InprocPort() override {
    std::lock_guard<std::mutex> lock(core_->mutex);
    auto& ports = core_->ports;
    ports.erase(std::remove(ports.begin(), ports.end(), this), ports.end());
  }

  // HARD-REAL-TIME on the interface; here test-only: takes the bus mutex.
  CanTxResult hrt_send(const CanFrame& frame) noexcept override {
    std::lock_guard<std::mutex> lock(core_->mutex);
    if (tx_full_) {
      ++counters_.tx_queue_full;
      return CanTxResult::kQueueFull;
    }
    if (state_ == CanBusState::kBusOff || !frame_valid(frame)) {
      ++counters_.tx_errors;
      return CanTxResult::kError;
    }
    ++counters_.tx_frames;
    ++core_->sent;
    if (core_->drop_pending > 0) {
      --core_->drop_pending;
      ++core_->dropped;
      return CanTxResult::kOk;
    }
    core_->deliver(frame, this);
    return CanTxResult::kOk;
  }

  // HARD-REAL-TIME on the interface; here test-only: mutex + condition variable.
  CanRxResult hrt_receive(RxFrame* out, int64_t timeout_ns) noexcept override {
    if (out == nullptr) return CanRxResult::kError;
    std::unique_lock<std::mutex> lock(core_->mutex);
    if (count_ == 0 && timeout_ns > 0) {
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::nanoseconds(timeout_ns);
      cv_.wait_until(lock, deadline, [this] { return count_ > 0; });
    }
    if (count_ == 0) return CanRxResult::kTimeout;
    const Entry& e = queue_[head_];
    *out = e.rx;
    head_ = (head_ + 1) % queue_.size();
    --count_;
    if (out->frame.flags & CanFrame::kFlagError) {
      ++counters_.error_frames;
      // A report of our own controller was applied by set_bus_state() already; decoding
      // it again could step the state back while older reports are still queued.
      if (!e.from_controller) set_state(decode_error_frame_state(out->frame, state_));
    } else {
      ++counters_.rx_frames;
    }
    return CanRxResult::kFrame;
  }

  bool set_filters(const CanFilter* filters, size_t n) noexcept override {
    if (n > 512 || (n > 0 && filters == nullptr)) return false;
    std::lock_guard<std::mutex> lock(core_->mutex);
    filters_.assign(filters, filters + n);
    accept_all_ = false;
    return true;
  }

  CanBusState hrt_bus_state() const noexcept override {
    std::lock_guard<std::mutex> lock(core_->mutex);
    return state_;
  }

  CanCounters counters() const noexcept override {
    std::lock_guard<std::mutex> lock(core_->mutex);
    return counters_;
  }

  // The rest is called by Core with the mutex held.
  void push(const RxFrame& rx, bool from_controller = false) {
    const bool is_error = rx.frame.flags & CanFrame::kFlagError;
    if (is_error ? !error_frames_ : !accepts(rx.frame)) return;
    if (count_ == queue_.size()) {
      ++counters_.rx_overflow;
      return;
    }
    queue_[(head_ + count_) % queue_.size()] = Entry{rx, from_controller};
    ++count_;
    cv_.notify_one();
  }

  void set_state(CanBusState state) {
    if (state == CanBusState::kBusOff && state_ != CanBusState::kBusOff) ++counters_.bus_off;
    state_ = state;
  }

  CanBusState state() const { return state_; }
  void set_tx_full(bool full) { tx_full_ = full; }

 private:
  bool accepts(const CanFrame& frame) const {
    if (accept_all_) return true;
    for (const CanFilter& f : filters_) {
      if (filter_match(f, frame)) return true;
    }
    return false;
  }

  std::shared_ptr<InprocBus::Core> core_;
  const bool error_frames_;
  mutable std::condition_variable cv_;
  struct Entry {
    RxFrame rx;
    bool from_controller;  // made by set_bus_state() for this port
  };
  std::vector<Entry> queue_;  // ring buffer, sized once at attach()
  size_t head_ = 0;
  size_t count_ = 0;
  bool accept_all_ = true;  // SocketCAN's default: one receive-all filter
  std::vector<CanFilter> filters_;
  bool tx_full_ = false;
  CanBusState state_ = CanBusState::kErrorActive;
  CanCounters counters_;
};

}  // namespace

InprocPort* InprocBus::Core::find(const CanPort* port) {
  for (InprocPort* p : ports) {
    if (static_cast<const CanPort*>(p) == port) return p;
  }
  return nullptr;
}

void InprocBus::Core::deliver(const CanFrame& frame, const InprocPort* sender) {
  RxFrame rx;
  rx.frame = frame;
  rx.timestamp_ns = clock ? clock->hrt_now_ns() : 0;
  for (InprocPort* p : ports) {
    if (p != sender) p->push(rx);
  }
}

InprocBus::InprocBus(Clock* timestamp_clock) : core_(std::make_shared<Core>(timestamp_clock)) {}

InprocBus::~InprocBus() = default;

std::unique_ptr<CanPort> InprocBus::attach(const InprocPortOptions& options) {
  auto port = std::make_unique<InprocPort>(core_, options);
  std::lock_guard<std::mutex> lock(core_->mutex);
  core_->ports.push_back(port.get());
  return port;
}

void InprocBus::drop_next(size_t k) {
  std::lock_guard<std::mutex> lock(core_->mutex);
  core_->drop_pending = k;
}

bool InprocBus::set_tx_queue_full(const CanPort* port, bool full) {
  std::lock_guard<std::mutex> lock(core_->mutex);
  if (port == nullptr) {
    for (InprocPort* p : core_->ports) p->set_tx_full(full);
    return true;
  }
  InprocPort* p = core_->find(port);
  if (p) p->set_tx_full(full);
  return p != nullptr;
}

bool InprocBus::set_bus_state(const CanPort* port, CanBusState state) {
  std::lock_guard<std::mutex> lock(core_->mutex);
  auto apply = [state](InprocPort* p) {
    if (p->state() == state) return;
    RxFrame rx;
    rx.frame = make_state_error_frame(p->state(), state);
    p->set_state(state);
    p->push(rx, /*from_controller=*/true);
  };
  if (port == nullptr) {
    for (InprocPort* p : core_->ports) apply(p);
    return true;
  }
  InprocPort* p = core_->find(port);
  if (p) apply(p);
  return p != nullptr;
}

void InprocBus::inject(const CanFrame& frame) {
  std::lock_guard<std::mutex> lock(core_->mutex);
  ++core_->sent;
  core_->deliver(frame, nullptr);
}

uint64_t InprocBus::frames_sent() const {
  std::lock_guard<std::mutex> lock(core_->mutex);
  return core_->sent;
}

uint64_t InprocBus::frames_dropped() const {
  std::lock_guard<std::mutex> lock(core_->mutex);
  return core_->dropped;
}

}  // namespace mrm
