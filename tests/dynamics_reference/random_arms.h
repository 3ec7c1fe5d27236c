// SPDX-License-Identifier: Apache-2.0
// Random arms and states for the reference tests (KDL, MuJoCo): masses,
// lengths, centres of mass inside the link, rod inertias, rotors; axes all
// parallel or random. Deterministic for a seeded generator.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "sim_bus/plant_params.h"

namespace mrm::sim::reference {

inline PlantParams random_arm(int n, bool spatial, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PlantParams p;
  p.n = n;
  p.gravity_m_s2 = 9.81;
  for (int i = 0; i < n; ++i) {
    JointPlantParams& j = p.joints[i];
    j.link_mass_kg = 0.2 + 3.0 * u(*rng);
    j.link_length_m = 0.05 + 0.4 * u(*rng);
    j.link_com_m = j.link_length_m * u(*rng);
    j.link_inertia_kgm2 = 1e-4 + 0.05 * u(*rng);
    j.rotor_inertia_kgm2 = 1e-6 + 5e-5 * u(*rng);
    j.gear_ratio = 20.0 + 140.0 * u(*rng);
    j.axis = (spatial && i > 0 && u(*rng) < 0.5) ? JointAxis::kPerpendicular : JointAxis::kParallel;
  }
  return p;
}

inline void random_state(int n, std::mt19937* rng, std::vector<double>* q,
                         std::vector<double>* qd) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-3.0, 3.0);
  q->resize(n);
  qd->resize(n);
  for (int i = 0; i < n; ++i) {
    (*q)[i] = angle(*rng);
    (*qd)[i] = rate(*rng);
  }
}

inline double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace mrm::sim::reference
