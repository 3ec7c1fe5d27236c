# A 12-joint chain on two buses: config/chain_6joint.yaml's six
# modules and six lighter ones after them, parallel axes, lying in a
# horizontal plane (gravity_m_s2 0: twelve links held up against gravity
# would load joint 1's motor beyond its 0.5 Nm). Its traffic does not fit one
# bus at 1 kHz (mrm-trace busload --config: 12 joints on one CAN FD bus load
# it 134.7 %): it runs on two CAN FD buses, joints 1-6 on the first, 7-12 on the
# second, on one SYNC clock. Joints 1-4 follow their trajectories at 0.2-0.4 of
# the 6-joint chain's amplitude (1, 1, 0.6, 0.6), and not for the motors: at full
# amplitude every motor needs at most 0.095 Nm, 0.19x its 0.5 Nm tau_max (joint 1,
# sadness: 0.073 Nm of friction and dynamics, the dynamics at most 0.0023 Nm, plus
# the taps' 0.022 Nm at the motor), so none saturates and the largest factor on
# joints 1-4's full amplitudes each motor carries is 1 (computed: `build/mrm-lab
# torque-need --config config/chain_12joint.yaml --scale 1=1,2=1,3=0.6,4=0.6
# --largest`; ctest sim_bus.TorqueNeed.*). The limit is the law's: at full
# amplitude ADRC's joint 1 (carrying 34 Im gamma^2, stretched) faults in
# delighting and fusion (max|e| 7.4 and 5.3 rad; sadness holds; measured, see
# docs/family-results.md). `axis:
# perpendicular` on a joint would turn it 90 degrees from the previous one (an arm with
# alternating axes; see joints[0].axis). Every key is required except `axis`; units
# are in the key names. The controller's model estimates (Table 1) are under
# each joint's `controller`; the gains of Table 1's conditions are in
# conditions.yaml; the situations of Table 2 in situations.yaml.
bench:
  name: twelve-joint horizontal chain on two CAN FD buses
  conditions_file: conditions.yaml
  situations_file: situations.yaml
  period_s: 0.001                 # control period h (1 kHz)
  amplifier_watchdog_cycles: 5    # simulated amplifier: no valid command for this many cycles -> zero torque
  lockstep_timeout_s: 2.0         # mrm-sim --lockstep: wait this long for a cycle's commands, then count a miss

bus:                              # the arm's bus (sim_bus/bench_config.h, BusPlan; PROTOCOL.md "CAN FD")
  format: fd                      # classic | fd: one FD bus carries 6 joints at 1 kHz within 70 % (classic 2)
  bitrate_bps: 1000000            # nominal: arbitration phase
  data_bitrate_bps: 5000000       # data phase, bit-rate switching
  load_limit: 0.7                 # mrm-trace busload --config / mrm-lab --bus plan with this margin
  buses:                          # the joints on each interface; mrm-lab --bus vcan0,vcan1 renames them in order
    - {interface: can0, joints: [1, 2, 3, 4, 5, 6]}
    - {interface: can1, joints: [7, 8, 9, 10, 11, 12]}

safety:                           # every joint module's supervision (firmware/module/safety_params.h)
  sensor_fault_cycles: 3          # N: missing/invalid sensor cycles -> fault within N+1
  frozen_sensor_cycles: 50        # torque reading bit-identical in this many valid samples -> sensor_frozen (0: off)
  fallback_mode: 0                # 0 zero torque | 1 damping with a torque cap
  fallback_damping_nms_per_rad: 5.0e-3
  fallback_torque_cap_nm: 0.05
  position_limit_rad: 3.2
  position_warn_rad: 3.0
  velocity_limit_rad_s: 3.0
  velocity_warn_rad_s: 2.0
  sync_timeout_s: 2.0
  sensor_deadline_s: 1.0
  status_every_cycles: 100

plant:
  gravity_m_s2: 0.0
  sensor_model: rigid             # rigid (paper's Assumption 1) | spring (stiff-spring torque sensor)
  spring_stiffness_nm_per_rad: 1.0e4
  spring_damping_ratio: 0.07
  substeps_per_cycle: 10          # RK4 steps per control period (1e-4 s)
  disturbance_mode: A             # A: link-side torque the sensor sees | B: unmeasured, in the motor equation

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
    link_mass_kg: 1.5
    link_length_m: 0.2
    link_com_m: 0.1
    link_inertia_kgm2: 0.008
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.2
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
  - axis: parallel
    link_mass_kg: 1.2
    link_length_m: 0.2
    link_com_m: 0.1
    link_inertia_kgm2: 0.006
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 1.0
    link_length_m: 0.18
    link_com_m: 0.09
    link_inertia_kgm2: 0.004
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.4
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
  - axis: parallel
    link_mass_kg: 0.8
    link_length_m: 0.15
    link_com_m: 0.075
    link_inertia_kgm2: 0.0025
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.4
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
  - axis: parallel
    link_mass_kg: 0.6
    link_length_m: 0.12
    link_com_m: 0.06
    link_inertia_kgm2: 0.0012
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.4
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
  - axis: parallel
    link_mass_kg: 0.4
    link_length_m: 0.1
    link_com_m: 0.05
    link_inertia_kgm2: 0.0006
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.4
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
  - axis: parallel
    link_mass_kg: 0.4
    link_length_m: 0.1
    link_com_m: 0.05
    link_inertia_kgm2: 0.000333
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 0.35
    link_length_m: 0.1
    link_com_m: 0.05
    link_inertia_kgm2: 0.000292
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 0.3
    link_length_m: 0.09
    link_com_m: 0.045
    link_inertia_kgm2: 0.000202
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 0.3
    link_length_m: 0.09
    link_com_m: 0.045
    link_inertia_kgm2: 0.000202
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 0.25
    link_length_m: 0.08
    link_com_m: 0.04
    link_inertia_kgm2: 0.000133
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 1
    trajectory_scale: 0.3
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
  - axis: parallel
    link_mass_kg: 0.2
    link_length_m: 0.08
    link_com_m: 0.04
    link_inertia_kgm2: 0.000107
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    disturbance_gain: 1.0
    trajectory_of_joint: 2
    trajectory_scale: 0.3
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
