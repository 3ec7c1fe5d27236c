// SPDX-License-Identifier: Apache-2.0
// The signal processing of an identification, offline (it allocates): a
// zero-phase low-pass applied alike to both sides of a regression (the model
// is linear in its inputs, so filtering both keeps it exact and keeps the
// encoder's quantization out of the differentiated angle), and central
// differences.
#pragma once

#include <vector>

namespace mrm::identify {

// Three passes of a centred moving average of 2 half + 1 samples (close to a
// Gaussian of sigma ~ 0.82 half); the ends use the samples there are.
std::vector<double> smooth(const std::vector<double>& x, int half);
// Central first and second differences with step h (the ends copy their
// neighbours').
std::vector<double> first_difference(const std::vector<double>& x, double h);
std::vector<double> second_difference(const std::vector<double>& x, double h);

}  // namespace mrm::identify
