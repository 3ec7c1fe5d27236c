// SPDX-License-Identifier: Apache-2.0
// Nonsingular terminal sliding mode term of the merged law (docs/control-law.md,
// step 2). Deviation from the paper's (25)-(28): the paper's
// s = e2 + beta e1^(q/p - 1) is a typo for s = e2 + beta sig(e1)^(q/p), and its
// derivative beta (q/p)|e1|^(q/p-1) is singular at e1 = 0; inside |e| <= delta
// the power is replaced by the C1 polynomial l1 e + l2 e|e| (same value and
// slope at delta), so g and g' are finite for every finite e.
// HARD-REAL-TIME.
#pragma once

namespace mrm::control {

struct TsmTerm {
  double g;        // sig(e)^r, blended near 0            [rad^r]
  double g_prime;  // dg/de                                [rad^(r-1)]
};

// The term for one joint's r = q/p in (0, 1) and delta > 0, with the blend's
// coefficients l1, l2 (powers of the constant delta) computed once: inside
// |e| <= delta, where a tracking joint spends its time, a step takes no power
// at all (two elementary::pow per step before: ~1.7k of the 2-joint bench's
// ~13k instructions per cycle, callgrind). The same expressions as before, so
// the same bits.
class TerminalSlidingMode {
 public:
  // Setup time.
  TerminalSlidingMode(double r, double delta) noexcept;
  // HARD-REAL-TIME. Odd symmetric in e.
  TsmTerm hrt_term(double e) const noexcept;

 private:
  double r_, delta_;
  double l1_, l2_;  // l1 e + l2 e|e| inside delta
};

// The same, for one e (tests, tools): TerminalSlidingMode(r, delta).hrt_term(e).
TsmTerm tsm_term(double e, double r, double delta) noexcept;

// s = e2 + beta g, e2 = edot + eta e (the paper's r, e2 and z2 are this one
// filtered error).
inline double sliding_surface(double e, double edot, double eta, double beta, double g) noexcept {
  return edot + eta * e + beta * g;
}

}  // namespace mrm::control
