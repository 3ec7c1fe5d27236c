// SPDX-License-Identifier: Apache-2.0
// Reset and fault handlers of the test images: FPU on, .data copied, .bss
// zeroed, static constructors run, then mcu_main(); its return value is the
// semihosting exit status. No newlib crt0 (-nostartfiles).
#include <cstdint>

#include "firmware/mcu/semihosting.h"

extern "C" {
extern uint32_t __data_start, __data_end, __data_load, __bss_start, __bss_end, __stack_top;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
int mcu_main();  // the image's entry (ISO C++ forbids calling main)
void Reset_Handler();
void reset_c();
}

namespace {

[[noreturn]] void fault_handler() {
  mrm::mcu::sh_write("mcu: fault exception (HardFault/MemManage/BusFault/UsageFault)\n");
  mrm::mcu::sh_exit(false);
}

}  // namespace

// The FPU must be on before any floating-point instruction: set CP10/CP11 to
// full access first, in assembly (the compiler may use d-registers anywhere).
extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b reset_c\n");
}

extern "C" __attribute__((noreturn)) void reset_c() {
  const uint32_t* src = &__data_load;
  for (uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (uint32_t* dst = &__bss_start; dst < &__bss_end;) *dst++ = 0;
  for (void (**f)() = __init_array_start; f < __init_array_end; ++f) (*f)();
  mrm::mcu::sh_exit(mcu_main() == 0);
}

// A pure virtual call cannot happen in correct code; stop loudly if it does.
extern "C" void __cxa_pure_virtual() { fault_handler(); }

using Handler = void (*)();
__attribute__((section(".vectors"), used)) const Handler kVectors[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    Reset_Handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,  // SVCall
    fault_handler,  // DebugMonitor
    nullptr,
    fault_handler,  // PendSV
    fault_handler,  // SysTick (never enabled as an interrupt)
};
