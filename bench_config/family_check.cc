// SPDX-License-Identifier: Apache-2.0
#include "bench_config/family_check.h"

#include <cstring>
#include <mutex>
#include <sstream>
#include <utility>
#include <vector>

#include "arm_config/arm_loader.h"
#include "loop_analysis/closed_loop_model.h"

namespace mrm::config {

namespace {

// The analysis costs ~10 ms per gain set; a bench repeats the same set for
// every joint of a module type, so each distinct set is analysed once. Benches
// may be loaded from several threads (mrm-lab sweep): the cache is locked.
analysis::WorstCase cached_worst_case(const control::JointControlParams& p) {
  static std::mutex mutex;
  static std::vector<std::pair<control::JointControlParams, analysis::WorstCase>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& [key, wc] : cache) {
    if (std::memcmp(&key, &p, sizeof p) == 0) return wc;
  }
  cache.emplace_back(
      p, analysis::worst_case(p, analysis::FamilyRange{}, analysis::LawVariant::kFirmware));
  return cache.back().second;
}

}  // namespace

std::string validate_joint_control(const control::JointControlParams& p, bool family_margins) {
  const std::string firmware = check_controller_params(p);
  if (!firmware.empty() || !family_margins) return firmware;
  std::ostringstream os;
  const analysis::WorstCase wc = cached_worst_case(p);
  if (wc.spectral_radius > analysis::kMaxSpectralRadius) {
    os << "gains unstable on an arm this module can be part of: spectral radius "
       << wc.spectral_radius << " > " << analysis::kMaxSpectralRadius << " at a carried inertia of "
       << wc.at_radius.carried_inertia_ratio << " x Im gamma^2, friction slope "
       << wc.at_radius.friction_slope_nms << " Nm s/rad (mrm-loop-analysis shows the range)";
    return os.str();
  }
  if (wc.min_damping < analysis::kMinDamping) {
    os << "gains too lightly damped on an arm this module can be part of: damping ratio "
       << wc.min_damping << " < " << analysis::kMinDamping << " (" << wc.min_damping_hz
       << " Hz) at a carried inertia of " << wc.at_damping.carried_inertia_ratio
       << " x Im gamma^2 (mrm-loop-analysis shows the range)";
    return os.str();
  }
  return "";
}

}  // namespace mrm::config
