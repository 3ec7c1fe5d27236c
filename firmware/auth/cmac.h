// SPDX-License-Identifier: Apache-2.0
// AES-128-CMAC (RFC 4493) with one key, the only crypto the bus needs. The
// narrow interface in front of mbedTLS: the firmware sees no library type,
// the host build links Debian's libmbedcrypto, the Cortex-M7 image the same
// sources compiled from Debian's mbedtls source package (firmware/mcu).
//
// set_key() prepares the key schedule once (mbedTLS allocates its context
// there: at boot, never on the real-time path); hrt_mac() then allocates
// nothing. A Cmac without a key computes nothing: hrt_mac() returns false.
#pragma once

#include <cstddef>
#include <cstdint>

namespace mrm::auth {

inline constexpr size_t kKeyBytes = 16;
inline constexpr size_t kMacBytes = 16;  // the full tag; frames carry a truncation

class Cmac {
 public:
  Cmac() noexcept;
  ~Cmac();
  Cmac(const Cmac&) = delete;
  Cmac& operator=(const Cmac&) = delete;

  // False when the library refuses (then the Cmac has no key).
  bool set_key(const uint8_t (&key)[kKeyBytes]) noexcept;
  bool has_key() const noexcept { return keyed_; }
  // Forgets the key.
  void clear() noexcept;
  // HARD-REAL-TIME. The tag of msg[0..len) into mac; false without a key.
  bool hrt_mac(const uint8_t* msg, size_t len, uint8_t (&mac)[kMacBytes]) const noexcept;

 private:
  // mbedtls_cipher_context_t, opaque here (cmac.cc checks the size).
  alignas(8) mutable unsigned char ctx_[128];
  bool keyed_ = false;
};

}  // namespace mrm::auth
