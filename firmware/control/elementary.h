// SPDX-License-Identifier: Apache-2.0
// The firmware's elementary functions: plain IEEE double arithmetic (Cody-Waite
// reduction, fdlibm's kernel polynomials and log), no libm. The control law
// calls these instead of std::exp / std::sin / std::pow because glibc and
// newlib (and glibc's FMA and non-FMA variants on x86-64) round differently in
// the last bit: with these, the host build and the Cortex-M7 build of the law
// compute the same bits (firmware/mcu/README.md shows it in an emulator).
// The plant's own functions (sim_bus/plant_math.h) use these kernels.
//
// Accuracy against glibc (tests/firmware/control/elementary_test.cc measures it):
// exp, expm1, log, sin, cos about 1 ulp; pow(x, y) = exp(y log x), whose
// error grows with |y log x| (at most 17 ulp measured over the law's range:
// bases 1e-9..10, exponents -1.5..1).
// Defined for every double input: exp overflows to inf and underflows through
// the subnormals to 0; sin/cos reduce |x| <= 2^19 pi/2 in two parts and larger
// |x| with an exact fmod by the double 2 pi first (which loses less than the
// ulp of such an x); log of a negative number is NaN; pow is for x >= 0.
// HARD-REAL-TIME: no state, no allocation, bounded work.
#pragma once

namespace mrm::control::elementary {

double exp(double x) noexcept;
double expm1(double x) noexcept;
double log(double x) noexcept;
// x >= 0 (NaN for x < 0); pow(0, y) is 0 for y > 0, 1 for y == 0, inf for y < 0.
double pow(double x, double y) noexcept;
void sincos(double x, double* s, double* c) noexcept;
double sin(double x) noexcept;
double cos(double x) noexcept;

}  // namespace mrm::control::elementary
