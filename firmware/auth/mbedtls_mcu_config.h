/* SPDX-License-Identifier: Apache-2.0 */
/* mbedTLS's configuration for the Cortex-M7 image (MBEDTLS_CONFIG_FILE in
 * firmware/auth/CMakeLists.txt): AES-128 and CMAC only, the AES tables in
 * flash, and the two contexts a key needs (set up once, at boot) from
 * mcu_platform.cc, since the image has no heap (firmware/mcu/no_heap.cc);
 * mbedtls_platform_zeroize from there too. */
#ifndef MRM_MBEDTLS_MCU_CONFIG_H
#define MRM_MBEDTLS_MCU_CONFIG_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif
void* mrm_auth_calloc(size_t n, size_t size);
void mrm_auth_free(void* p);
#ifdef __cplusplus
}
#endif

#define MBEDTLS_AES_C
#define MBEDTLS_AES_ROM_TABLES
#define MBEDTLS_AES_FEWER_TABLES
#define MBEDTLS_CIPHER_C
#define MBEDTLS_CMAC_C
#define MBEDTLS_PLATFORM_C
#define MBEDTLS_PLATFORM_MEMORY
#define MBEDTLS_PLATFORM_CALLOC_MACRO mrm_auth_calloc
#define MBEDTLS_PLATFORM_FREE_MACRO mrm_auth_free
#define MBEDTLS_PLATFORM_NO_STD_FUNCTIONS
#define MBEDTLS_PLATFORM_ZEROIZE_ALT

#include "mbedtls/check_config.h"

#endif
