// SPDX-License-Identifier: Apache-2.0
#include "firmware/auth/cmac.h"

#include <mbedtls/cipher.h>
#include <mbedtls/cmac.h>

#include <new>

namespace mrm::auth {
namespace {
static_assert(sizeof(mbedtls_cipher_context_t) <= 128, "Cmac::ctx_ too small for mbedTLS");
static_assert(alignof(mbedtls_cipher_context_t) <= 8, "Cmac::ctx_ under-aligned for mbedTLS");
}  // namespace

#define MRM_CMAC_CTX reinterpret_cast<mbedtls_cipher_context_t*>(ctx_)

Cmac::Cmac() noexcept { mbedtls_cipher_init(new (ctx_) mbedtls_cipher_context_t); }

Cmac::~Cmac() { mbedtls_cipher_free(MRM_CMAC_CTX); }

void Cmac::clear() noexcept {
  mbedtls_cipher_free(MRM_CMAC_CTX);
  mbedtls_cipher_init(MRM_CMAC_CTX);
  keyed_ = false;
}

bool Cmac::set_key(const uint8_t (&key)[kKeyBytes]) noexcept {
  clear();
  const mbedtls_cipher_info_t* info = mbedtls_cipher_info_from_type(MBEDTLS_CIPHER_AES_128_ECB);
  if (info == nullptr || mbedtls_cipher_setup(MRM_CMAC_CTX, info) != 0 ||
      mbedtls_cipher_cmac_starts(MRM_CMAC_CTX, key, 8 * kKeyBytes) != 0) {
    clear();
    return false;
  }
  keyed_ = true;
  return true;
}

// reset + update + finish with the key set up in set_key() (mbedtls/cmac.h):
// nothing is set up or allocated here.
bool Cmac::hrt_mac(const uint8_t* msg, size_t len, uint8_t (&mac)[kMacBytes]) const noexcept {
  if (!keyed_ || mbedtls_cipher_cmac_reset(MRM_CMAC_CTX) != 0) return false;
  if (len > 0 && mbedtls_cipher_cmac_update(MRM_CMAC_CTX, msg, len) != 0) return false;
  return mbedtls_cipher_cmac_finish(MRM_CMAC_CTX, mac) == 0;
}

#undef MRM_CMAC_CTX

}  // namespace mrm::auth
