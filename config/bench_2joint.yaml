# The 2-joint bench of docs/control-law.md ("The simulated bench"):
# two modules with parallel axes in a vertical plane (gravity acts, joint 2
# sees the rotor coupling of joint 1's motion). A joint's `axis` may turn it
# 90 degrees from the previous one (alternating axes: a spatial arm, see
# joints[0].axis). Every key is required except `axis`, `plant.integrator` and the
# friction drift (`plant.friction_scale_start`, `friction_scale_end`, `friction_ramp_s`:
# the true friction times a scale ramped over the run; default none); units
# are in the key names. The controller's model estimates (Table 1) are under
# each joint's `controller`; the gains of Table 1's conditions are in
# conditions.yaml; the situations of Table 2 in situations.yaml.
bench:
  name: two-joint vertical bench
  conditions_file: conditions.yaml
  situations_file: situations.yaml
  period_s: 0.001                 # control period h (1 kHz)
  amplifier_watchdog_cycles: 5    # simulated amplifier: no valid command for this many cycles -> zero torque
  lockstep_timeout_s: 2.0         # mrm-sim --lockstep: wait this long for a cycle's commands, then count a miss
                                  # (generous: a loaded CI machine running user-mode Linux stalls for 100s of ms)

safety:                           # every joint module's supervision (firmware/module/safety_params.h)
  sensor_fault_cycles: 3          # N: missing/invalid sensor cycles -> fault within N+1
  frozen_sensor_cycles: 50        # torque reading bit-identical in this many valid samples -> sensor_frozen (0: off)
  fallback_mode: zero_torque      # zero_torque | damping (with a torque cap)
  fallback_damping_nms_per_rad: 5.0e-3
  fallback_torque_cap_nm: 0.05
  position_limit_rad: 3.2
  position_warn_rad: 3.0
  velocity_limit_rad_s: 3.0
  velocity_warn_rad_s: 2.0
  sync_timeout_s: 2.0             # lock-step: no SYNC this long -> fault (the bench master is gone)
  sensor_deadline_s: 1.0          # lock-step: no valid sensor frame this long after SYNC -> hold (< lockstep_timeout_s)
  status_every_cycles: 100

plant:
  gravity_m_s2: 9.81
  sensor_model: rigid             # rigid (paper's Assumption 1) | spring (stiff-spring torque sensor)
  spring_stiffness_nm_per_rad: 1.0e4
  spring_damping_ratio: 0.07
  integrator: rosenbrock2          # optional, default rk4. rosenbrock2: ROS2, linearly
                                  # implicit in the friction's stiff slope (sim_bus/plant.h), stable in the
                                  # stiction zone at any step; RK4 needs >= 5 steps there (|lambda| dt = 2.2 < 2.78)
  substeps_per_cycle: 2           # integrator steps per control period (1e-3 s); halving changes no metric
                                  # beyond its floor, nor does RK4 at 10 (tests/sim_bus). The spring sensor
                                  # takes rosenbrock2 at 4 (implicit in the spring too).
  disturbance_mode: A             # A: link-side torque the sensor sees | B: unmeasured, in the motor equation
                                  # B at disturbance_gain 1.0 puts Table 2's torque undivided in the motor
                                  # equation (sadness: 2.2 Nm against the motor's 0.5 Nm limit: beyond the
                                  # motor). The comparable stress is gain 1/gamma = 0.01 (the link torque
                                  # through the gear), as config/family/*_mode_b.yaml use.

sensors:
  encoder_resolution_rad: 7.7e-6
  torque_bias_nm: 0.015
  torque_noise_sigma_nm: 0.01

joints:
  - axis: parallel                # optional, default parallel: joint 1 turns about the base's horizontal
                                  # axis (gravity acts on it). Later joints: parallel (same axis as the
                                  # previous joint) | perpendicular (turned 90 deg about the previous link:
                                  # z_i = y_{i-1} = z_{i-1} x x_{i-1}, so joint 2's axis is vertical while link 1
                                  # is horizontal). Conventions, inertias, rotors: sim_bus/README.md
    link_mass_kg: 2.0
    link_length_m: 0.25
    link_com_m: 0.14
    link_inertia_kgm2: 0.012
    rotor_inertia_kgm2: 1.2e-5    # Table 1: 120 g*cm^2
    gear_ratio: 100               # the paper's 0.9 cannot be a reduction (docs/control-law.md)
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 1.0
    true_friction:                # 10-15 % off the controller's estimates
      bf_nms_per_rad: 13.0e-3
      fc_nm: 34.0e-3
      fs_nm: 36.0e-3
      ftau_s2_per_rad2: 22.0
      fq_amplitude_nm: 3.0e-3
      fq_wavenumber: 3.0
      stiction_v_rad_s: 5.0e-3
    controller:                   # Table 1 model estimates (motor side)
      bf_hat_nms_per_rad: 12.0e-3
      fc_hat_nm: 30.0e-3
      fs_hat_nm: 40.0e-3
      ftau_hat_s2_per_rad2: 20.0
  - axis: parallel
    link_mass_kg: 1.2
    link_length_m: 0.25
    link_com_m: 0.12
    link_inertia_kgm2: 0.007
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 1.0
    true_friction:
      bf_nms_per_rad: 13.0e-3
      fc_nm: 34.0e-3
      fs_nm: 36.0e-3
      ftau_s2_per_rad2: 22.0
      fq_amplitude_nm: 3.0e-3
      fq_wavenumber: 3.0
      stiction_v_rad_s: 5.0e-3
    controller:
      bf_hat_nms_per_rad: 12.0e-3
      fc_hat_nm: 30.0e-3
      fs_hat_nm: 40.0e-3
      ftau_hat_s2_per_rad2: 20.0
