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

// r = q/p in (0, 1); delta > 0. Odd symmetric in e.
TsmTerm tsm_term(double e, double r, double delta) noexcept;

// s = e2 + beta g, e2 = edot + eta e (the paper's r, e2 and z2 are this one
// filtered error).
inline double sliding_surface(double e, double edot, double eta, double beta, double g) noexcept {
  return edot + eta * e + beta * g;
}

}  // namespace mrm::control
