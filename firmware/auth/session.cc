// SPDX-License-Identifier: Apache-2.0
#include "firmware/auth/session.h"

namespace mrm::auth {

bool FailureRun::hrt_fail(uint32_t now) noexcept {
  if (count_ == 0 || now - start_ >= window_) {
    count_ = 0;
    start_ = now;
  }
  // The frames_-th of a window reports; the rest of the window does not (a
  // flood of forgeries must not become a flood of EMCYs).
  return ++count_ == frames_;
}

void Session::configure(const Keys* keys, uint32_t min_epoch) noexcept {
  epoch_ = min_epoch;
  have_sync_ = have_nmt_ = false;
  if (keys == nullptr || !master_.set_key(keys->master) || !node_.set_key(keys->node)) {
    // One key alone is no use: with either missing, nothing verifies.
    master_.clear();
    node_.clear();
  }
}

bool Session::hrt_accept_sync(const CanFrame& f, CanFrame* plain) noexcept {
  Freshness fv;
  if (!carried_freshness(f, &fv) || fv.epoch < epoch_) return false;
  if (fv.epoch == epoch_ && have_sync_ && fv.counter <= last_sync_) return false;  // a replay
  if (hrt_verify(f, master_, fv, plain) != AuthResult::kOk) return false;
  if (fv.epoch != epoch_) have_nmt_ = false;  // the master's next boot
  epoch_ = fv.epoch;
  have_sync_ = true;
  last_sync_ = fv.counter;
  return true;
}

bool Session::hrt_accept_nmt(const CanFrame& f, uint8_t own_node, CanFrame* plain) noexcept {
  Freshness fv;
  if (!carried_freshness(f, &fv) || fv.epoch < epoch_) return false;
  if (fv.epoch == epoch_ && have_nmt_ && fv.counter <= last_nmt_) return false;
  constexpr uint8_t kNodeByte = wire::byte_of("NMT", "Node");  // folded: never a runtime lookup
  const uint8_t target = f.data[kNodeByte];
  if (target != 0 && target != own_node) return false;  // another node's key: not ours to check
  if (hrt_verify(f, target == 0 ? master_ : node_, fv, plain) != AuthResult::kOk) return false;
  if (fv.epoch != epoch_) have_sync_ = false;
  epoch_ = fv.epoch;
  have_nmt_ = true;
  last_nmt_ = fv.counter;
  return true;
}

bool Session::hrt_accept_cycle_frame(const CanFrame& f, uint32_t now, CanFrame* plain) noexcept {
  uint8_t cycle = 0;
  if (!cycle_byte_of(f, &cycle)) return false;
  return hrt_verify(f, node_, {epoch_, counter_for_cycle_byte(now, cycle)}, plain) ==
         AuthResult::kOk;
}

bool cycle_byte_of(const CanFrame& f, uint8_t* cycle) noexcept {
  const wire::Message* m = auth_layout(f.id);
  if (m == nullptr || m->auth_dlc == 0 || f.len != m->auth_dlc) return false;
  for (uint8_t i = 0; i < m->signal_count; ++i) {
    if (wire::same_name(m->signals[i].name, "Cycle")) {
      *cycle = f.data[m->signals[i].start_bit / 8];
      return true;
    }
  }
  return false;
}

}  // namespace mrm::auth
