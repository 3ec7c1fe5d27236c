# Table 1's three control conditions, plus the parameters the paper does not
# give (docs/control-law.md; firmware/DEVIATIONS.md row 13), motor
# side. Each key is listed by `mrm-lab params` with its unit and range.
# Table 1's row "alpha" is not used: it is most plausibly the filtered-error
# gain, which here is eta (one gain for the paper's lambda, eta and k1).
common:
  tsm_delta_rad: 1.0e-3
  torque_fb_direct_share: 0.7    # alpha: docs/loop-analysis.md (stable for any carried inertia)
  torque_fb_lowpass_hz: 1.5      # the other 1 - alpha of tau_s/gamma passes this low-pass
  torque_fb_start_s: 0.3         # whole feedback for this long after start: the static load at once
  eso_omega0_rad_s: 400.0        # omega0 h = 0.4 at 1 kHz (sensor-synchronous ESO, loop-analysis.md)
  eso_ramp_s: 0.2
  velocity_source: filtered_difference  # filtered_difference | eso_x2
  velocity_filter_hz: 150.0
  friction_v_eps_rad_s: 5.0e-3
  rho_f_nm: 3.0e-3
  eps_f_rad_s: 0.02
  rho_n_nm: 2.5e-3
  eps_n: 0.02
  adapt_gain: 1.0e-4
  adapt_deadzone_rad_s: 2.0e-4
  adapt_bound_frac: 0.5
  friction_scale_gain_per_s: 0.2 # ADRC's friction-scale observer (control-law.md step 9): 5 s
  friction_scale_min: 0.4        # its projection: covers true friction 0.5x-1.6x the estimates
  friction_scale_max: 1.8
  friction_scale_floor_nm: 0.03  # the step is normalised by f_model^2 + this^2
  friction_scale_band: 0.2       # scale 1 applied while the estimate is within 0.2 of 1
  friction_scale_dip_exponent: 1.5  # the model dip fs sqrt(2 ftau) e^-1/2 scales lambda^1.5 (loop-analysis.md)
  stribeck_velocity: measured    # desired | measured: the Stribeck term's velocity (step 4')
  tau_max_nm: 0.5
  baseline_rho_h_nm: 10.0e-3
  baseline_eps_h_rad_s: 0.01

conditions:
  one:   {eta_per_s: 5.0, beta: 1.2, tsm_p: 5, tsm_q: 3, k_per_s: 1.2}
  two:   {eta_per_s: 2.0, beta: 0.9, tsm_p: 7, tsm_q: 5, k_per_s: 1.1}
  three: {eta_per_s: 4.0, beta: 1.1, tsm_p: 9, tsm_q: 7, k_per_s: 0.8}
