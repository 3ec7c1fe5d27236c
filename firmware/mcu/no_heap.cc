// SPDX-License-Identifier: Apache-2.0
// No heap on the MCU. The link wraps every allocation entry point (malloc,
// calloc, realloc, free, their reentrant forms, memalign, operator new in all
// its forms: CMakeLists.txt, MRM_MCU_NO_HEAP_FLAGS) to a __wrap_ symbol that
// nothing defines, so any call to one fails the link with "undefined
// reference to `__wrap_malloc'" (no_heap_probe.cc is the test of that).
//
// operator delete is the one exception: every class with a virtual destructor
// (CanPort) has a deleting destructor in its vtable that names it, though
// nothing can reach it without a new. It stops the image if it is ever called.
#include <cstddef>
#include <new>

#include "firmware/mcu/semihosting.h"

namespace {
[[noreturn]] void no_delete() {
  mrm::mcu::sh_write("mcu: operator delete called (there is no heap)\n");
  mrm::mcu::sh_exit(false);
}
}  // namespace

void operator delete(void*) noexcept { no_delete(); }
void operator delete(void*, std::size_t) noexcept { no_delete(); }
void operator delete(void*, std::align_val_t) noexcept { no_delete(); }
void operator delete(void*, std::size_t, std::align_val_t) noexcept { no_delete(); }
