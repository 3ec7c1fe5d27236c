// SPDX-License-Identifier: Apache-2.0
#include "bench_config/family_check.h"

#include <sstream>

#include "arm_config/arm_loader.h"
#include "bench_config/margin_cache.h"
#include "loop_analysis/closed_loop_model.h"

namespace mrm::config {

std::string validate_joint_control(const control::JointControlParams& p, bool family_margins) {
  const std::string firmware = check_controller_params(p);
  if (!firmware.empty() || !family_margins) return firmware;
  std::ostringstream os;
  // Once per distinct gain set, in the process and on disk (margin_cache.h).
  const analysis::WorstCase wc =
      cached_worst_case(p, analysis::FamilyRange{}, analysis::LawVariant::kFirmware);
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
