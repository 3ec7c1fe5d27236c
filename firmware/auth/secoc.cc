// SPDX-License-Identifier: Apache-2.0
#include "firmware/auth/secoc.h"

#include <cstring>

namespace mrm::auth {
namespace {

using wire::Message;
using wire::Signal;

constexpr uint8_t kMaxNodeOffset = 63;

const Signal* auth_field(const Message& m, const char* name) noexcept {
  for (uint8_t i = 0; i < m.auth_signal_count; ++i) {
    if (wire::same_name(m.auth_signals[i].name, name)) return &m.auth_signals[i];
  }
  return nullptr;
}

void put_u32(uint8_t* p, uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
uint32_t get_u32(const uint8_t* p) noexcept {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(p[i]) << (8 * i);
  return v;
}

// The truncated tag of f (its auth_dlc bytes but the Mac) under fv.
bool tag_of(const CanFrame& f, const Message& m, const Cmac& key, Freshness fv,
            uint8_t (&tag)[wire::kAuthMacBytes]) noexcept {
  const uint8_t covered = static_cast<uint8_t>(m.auth_dlc - wire::kAuthMacBytes);
  uint8_t msg[2 + 64 + 8];
  msg[0] = static_cast<uint8_t>(f.id);
  msg[1] = static_cast<uint8_t>(f.id >> 8);
  std::memcpy(msg + 2, f.data, covered);
  put_u32(msg + 2 + covered, fv.epoch);
  put_u32(msg + 6 + covered, fv.counter);
  uint8_t full[kMacBytes];
  if (!key.hrt_mac(msg, 2u + covered + 8u, full)) return false;
  std::memcpy(tag, full, sizeof tag);
  return true;
}

}  // namespace

const Message* auth_layout(uint32_t can_id) noexcept {
  for (const Message& m : wire::kMessages) {
    const bool match = m.per_node ? can_id > m.base_id && can_id <= m.base_id + kMaxNodeOffset
                                  : can_id == m.base_id;
    if (match) return m.auth_dlc != 0 ? &m : nullptr;
  }
  return nullptr;
}

bool hrt_protect(CanFrame* f, const Cmac& key, Freshness fv) noexcept {
  const Message* m = auth_layout(f->id);
  if (m == nullptr || f->len != m->fd_dlc || !(f->flags & CanFrame::kFlagFd) || !key.has_key())
    return false;
  // In place (no copy of the frame on the stack of the real-time path).
  std::memset(f->data + m->fd_dlc, 0, m->auth_dlc - m->fd_dlc);
  f->len = m->auth_dlc;
  if (const Signal* e = auth_field(*m, "Epoch")) put_u32(f->data + e->start_bit / 8, fv.epoch);
  if (const Signal* s = auth_field(*m, "Sequence")) put_u32(f->data + s->start_bit / 8, fv.counter);
  uint8_t tag[wire::kAuthMacBytes];
  if (!tag_of(*f, *m, key, fv, tag)) {
    f->len = m->fd_dlc;  // the library failed: the frame as it was (its tail zeroed)
    return false;
  }
  std::memcpy(f->data + m->auth_dlc - wire::kAuthMacBytes, tag, sizeof tag);
  return true;
}

bool carried_freshness(const CanFrame& f, Freshness* fv) noexcept {
  const Message* m = auth_layout(f.id);
  if (m == nullptr || f.len != m->auth_dlc) return false;
  const Signal* e = auth_field(*m, "Epoch");
  if (e == nullptr) return false;
  const Signal* s = auth_field(*m, "Sequence");
  fv->epoch = get_u32(f.data + e->start_bit / 8);
  // SYNC: its Counter signal (bytes 0..3) is the low word.
  fv->counter = get_u32(f.data + (s != nullptr ? s->start_bit / 8 : 0));
  return true;
}

AuthResult hrt_verify(const CanFrame& f, const Cmac& key, Freshness fv, CanFrame* plain) noexcept {
  const Message* m = auth_layout(f.id);
  if (m == nullptr) return AuthResult::kNotProtected;
  if (f.len != m->auth_dlc || !(f.flags & CanFrame::kFlagFd)) return AuthResult::kWrongLength;
  uint8_t tag[wire::kAuthMacBytes];
  if (!tag_of(f, *m, key, fv, tag)) return AuthResult::kBadMac;
  // Constant time: a timing side channel would not tell a forger which byte is wrong.
  uint8_t diff = 0;
  for (uint8_t i = 0; i < wire::kAuthMacBytes; ++i)
    diff |= static_cast<uint8_t>(tag[i] ^ f.data[m->auth_dlc - wire::kAuthMacBytes + i]);
  if (diff != 0) return AuthResult::kBadMac;
  *plain = f;
  std::memset(plain->data + m->fd_dlc, 0, sizeof plain->data - m->fd_dlc);
  plain->len = m->fd_dlc;
  return AuthResult::kOk;
}

}  // namespace mrm::auth
