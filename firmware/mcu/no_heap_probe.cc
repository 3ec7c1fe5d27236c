// SPDX-License-Identifier: Apache-2.0
// Must NOT link (ctest mcu.no_heap): the MCU link has no heap, so a malloc or
// a new anywhere is an undefined __wrap_ symbol. The results escape through
// volatiles so that the compiler cannot elide either allocation.
#include <cstdlib>

void* volatile g_sink_malloc;
int* volatile g_sink_new;

extern "C" int mcu_main() {
  g_sink_malloc = std::malloc(16);
  g_sink_new = new int(3);
  return 0;
}
