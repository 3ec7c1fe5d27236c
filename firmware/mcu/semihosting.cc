// SPDX-License-Identifier: Apache-2.0
#include "firmware/mcu/semihosting.h"

namespace mrm::mcu {

namespace {

constexpr int kSysWrite0 = 0x04, kSysGetCmdline = 0x15, kSysExit = 0x18;
constexpr uint32_t kStoppedApplicationExit = 0x20026, kStoppedRunTimeError = 0x20023;

int semihost(int op, const void* arg) noexcept {
  register int r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void sh_write(const char* text) noexcept { semihost(kSysWrite0, text); }

bool sh_cmdline(char* buf, int size) noexcept {
  struct {
    char* buf;
    int size;
  } block = {buf, size};
  return semihost(kSysGetCmdline, &block) == 0;
}

void sh_exit(bool success) noexcept {
  // 32-bit ARM: the parameter is the reason code itself.
  semihost(kSysExit,
           reinterpret_cast<const void*>(success ? kStoppedApplicationExit : kStoppedRunTimeError));
  for (;;) {
  }
}

Line& Line::s(const char* t) noexcept {
  while (*t && n_ < static_cast<int>(sizeof buf_) - 2) buf_[n_++] = *t++;
  return *this;
}

Line& Line::u(uint64_t v) noexcept {
  char d[24];
  int k = 0;
  do {
    d[k++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v);
  while (k && n_ < static_cast<int>(sizeof buf_) - 2) buf_[n_++] = d[--k];
  return *this;
}

Line& Line::i(int64_t v) noexcept {
  if (v < 0) {
    s("-");
    return u(static_cast<uint64_t>(-v));
  }
  return u(static_cast<uint64_t>(v));
}

Line& Line::hex(const uint8_t* b, int n) noexcept {
  static const char kDigits[] = "0123456789ABCDEF";
  for (int k = 0; k < n && n_ < static_cast<int>(sizeof buf_) - 3; ++k) {
    buf_[n_++] = kDigits[b[k] >> 4];
    buf_[n_++] = kDigits[b[k] & 15];
  }
  return *this;
}

void Line::put() noexcept {
  buf_[n_++] = '\n';
  buf_[n_] = 0;
  sh_write(buf_);
  n_ = 0;
}

}  // namespace mrm::mcu
