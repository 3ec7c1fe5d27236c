// SPDX-License-Identifier: Apache-2.0
// The interaction monitor's and the yielding policy's settings, one table per
// joint (param_table.h): loaded from the bench file's optional `interaction`
// section (every joint) and `joints[i].interaction` (that joint), listed by
// `mrm-lab params`. Torques are LINK side. The thresholds scale with the
// module: an absolute floor as a share of the module's link torque capacity
// (gear_ratio * tau_max_nm) and a multiple of the residual's own noise, which
// the monitor measures in quiet motion; times are the human's, not the
// module's (docs/interaction.md).
#pragma once

#include <cstddef>

#include "firmware/control/param_table.h"

// clang-format off
#define MRM_INTERACTION_PARAMS(X, E)                                                              \
  X(residual_lowpass_hz,  40.0,  1.0,  1e3,  "Hz",  "low-pass of the contact residual (noise against onset latency)") \
  X(baseline_hz,          0.25,  0.01, 10.0, "Hz",  "corner of the second-order baseline that takes up the motion's own torque (below a handshake's frequency)") \
  X(noise_window_s,       4.0,   0.1,  600., "s",   "window of the residual's noise estimate (quiet cycles only)") \
  X(onset_sigma,          6.0,   1.0,  100., "1",   "onset threshold: this many noise RMS of the residual") \
  X(onset_floor_frac,     2e-3,  0.0,  1.0,  "1",   "onset threshold at least this share of the link torque capacity gear_ratio * tau_max_nm") \
  X(peak_gain,            1.2,   0.0,  100., "1",   "onset threshold at least this times the envelope of the quiet residual's peaks (0: off)") \
  X(peak_window_s,        30.0,  0.1,  3600., "s",  "decay time of the quiet peaks' envelope") \
  X(peak_rise_s,          2.0,   1e-3, 600., "s",   "once settled, the threshold the envelope sets rises by at most its floor in this time") \
  X(x3_floor_friction,    1.5,   0.0,  100., "1",   "the observer channel's threshold at least this times gamma * max(fs_hat_nm, fc_hat_nm): its friction misfit at velocity reversals") \
  X(release_frac,         0.5,   0.05, 1.0,  "1",   "a lobe ends below this share of the onset threshold (hysteresis)") \
  X(gap_s,                0.8,   0.01, 60.0, "s",   "quiet this long ends an episode (longer than a pulse train's spacing)") \
  X(min_lobe_s,           3e-3,  0.0,  1.0,  "s",   "an episode whose lobes are all shorter than this is noise (class none, not counted)") \
  X(tap_max_s,            0.12,  1e-3, 10.0, "s",   "a lobe longer than this is a sustained contact (handshake), shorter a pulse") \
  X(beat_min_pulses,      3.0,   2.0,  100., "1",   "pulses of one episode that make it a beating (fewer: a tap)") \
  X(yield_enable,         0.0,   0.0,  1.0,  "1",   "yielding policy: 1 on, 0 off (off: the law alone, bit for bit)") \
  X(yield_torque_frac,    0.02,  0.0,  1.0,  "1",   "yield on a contact above this share of the link torque capacity (or on a beating)") \
  X(yield_stiffness_frac, 1.0,   0.0,  1e3,  "1/rad", "stiffness while yielding: motor torque per link rad of tracking error, as a share of tau_max_nm") \
  X(yield_damping_frac,   0.1,   0.0,  10.0, "s/rad", "damping while yielding: motor torque per link rad/s of velocity error, as a share of tau_max_nm") \
  X(yield_enter_s,        0.02,  1e-3, 1.0,  "s",   "ramp from the law to the compliant torque") \
  X(yield_release_s,      0.5,   1e-3, 10.0, "s",   "ramp back to the law after the release") \
  X(yield_hold_s,         0.3,   0.0,  10.0, "s",   "the episode's contact must have been quiet this long before the release ramp starts") \
  X(yield_max_s,          60.0,  0.01, 600., "s",   "compliant at most this long; then back to the law, and no new yield before the episode ends")
// clang-format on

namespace mrm::interaction {

struct InteractionParams {
  MRM_PARAM_MEMBERS(MRM_INTERACTION_PARAMS)
};

const control::ParamInfo<InteractionParams>* interaction_param_table(size_t* count) noexcept;

}  // namespace mrm::interaction
