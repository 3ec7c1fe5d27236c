// Must NOT link (ctest mcu.no_heap): the MCU link has no heap, so a malloc or
// a new anywhere is an undefined __wrap_ symbol.
#include <cstdlib>

extern "C" int mcu_main() {
  void* p = std::malloc(16);
  int* q = new int(3);
  return p != nullptr && *q == 3;
}
