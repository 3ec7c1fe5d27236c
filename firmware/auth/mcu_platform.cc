// SPDX-License-Identifier: Apache-2.0
// The Cortex-M7 image's platform functions for mbedTLS (mbedtls_mcu_config.h).
//
// Allocation: a key's
// cipher and CMAC contexts, taken from a fixed pool when the key is set (at
// boot, never on the real-time path). Nothing is given back: a joint sets
// its two keys once. An exhausted pool returns null, mbedTLS fails the
// setup, and the Cmac stays without a key (the joint stays safe).
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {
constexpr size_t kPoolBytes = 2048;
alignas(8) unsigned char pool[kPoolBytes];
size_t used = 0;
}  // namespace

extern "C" void* mrm_auth_calloc(size_t n, size_t size) {
  if (size != 0 && n > (kPoolBytes - used) / size) return nullptr;
  const size_t bytes = (n * size + 7u) & ~size_t{7};
  if (bytes > kPoolBytes - used) return nullptr;
  void* p = pool + used;
  used += bytes;
  std::memset(p, 0, bytes);
  return p;
}

extern "C" void mrm_auth_free(void*) {}

// Zeroize without mbedTLS's call through a volatile pointer to memset: the
// stack check (firmware/mcu/stack_depth.py) follows no indirect call it has
// no rule for, and a volatile store is not optimised away either.
extern "C" void mbedtls_platform_zeroize(void* buf, size_t len) {
  volatile unsigned char* p = static_cast<volatile unsigned char*>(buf);
  while (len-- > 0) *p++ = 0;
}
