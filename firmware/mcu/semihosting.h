// SPDX-License-Identifier: Apache-2.0
// ARM semihosting (BKPT 0xAB): output, command line and exit through the
// debugger, here QEMU's -semihosting. Test images only; the firmware itself
// does no I/O.
#pragma once

#include <cstdint>

namespace mrm::mcu {

void sh_write(const char* text) noexcept;  // SYS_WRITE0 to the host's stdout
// SYS_GET_CMDLINE: the image's command line (QEMU: kernel name + -append).
bool sh_cmdline(char* buf, int size) noexcept;
[[noreturn]] void sh_exit(bool success) noexcept;  // QEMU exits 0 or 1

// A line of text built without printf (newlib's printf may allocate).
class Line {
 public:
  Line& s(const char* t) noexcept;
  Line& u(uint64_t v) noexcept;
  Line& i(int64_t v) noexcept;
  Line& hex(const uint8_t* b, int n) noexcept;
  void put() noexcept;  // writes it with a newline, then clears

 private:
  char buf_[256];
  int n_ = 0;
};

}  // namespace mrm::mcu
