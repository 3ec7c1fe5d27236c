# Table 2's three emotional-pHRI situations with the trajectories of the
# paper's section IV ("(3/10) sin(pi/20) t" read as 0.3 sin(pi t / 20)).
# Disturbances are human-contact torques in Nm at Table 2's bounds, applied
# to every joint times its disturbance_gain, in the plant's disturbance_mode.
# Numbers may be written as pi, pi/20, 2*pi/3.
situations:
  delighting:                    # situation one: a handshake, twice
    condition: one
    duration_s: 120
    seed: 11
    disturbance_bound_nm: 0.3
    trajectories:
      - [{amplitude_rad: 0.3, omega_rad_s: pi/20}, {amplitude_rad: pi/18, omega_rad_s: pi/10}]
      - [{amplitude_rad: 0.2, omega_rad_s: pi/10}, {amplitude_rad: pi/9, omega_rad_s: pi/20}]
    handshakes:
      - {start_s: 20, end_s: 28, amplitude_nm: 0.3, ramp_s: 1.0, freq_min_hz: 1.0, freq_max_hz: 2.0}
      - {start_s: 70, end_s: 78, amplitude_nm: 0.3, ramp_s: 1.0, freq_min_hz: 1.0, freq_max_hz: 2.0}
    pulses: []
  sadness:                       # situation two: taps at 30 s and 90 s
    condition: two
    duration_s: 120
    seed: 22
    disturbance_bound_nm: 2.2
    trajectories:
      - [{amplitude_rad: -0.1, omega_rad_s: pi/15}, {amplitude_rad: -pi/12, omega_rad_s: pi/30}]
      - [{amplitude_rad: -0.2, omega_rad_s: pi/10}, {amplitude_rad: -pi/6, omega_rad_s: pi/20}]
    handshakes: []
    pulses:
      - {start_s: 30, end_s: 30, interval_s: 1.0, width_s: 0.03, amplitude_nm: 2.2, amplitude_min_frac: 1.0}
      - {start_s: 90, end_s: 90, interval_s: 1.0, width_s: 0.03, amplitude_nm: 2.2, amplitude_min_frac: 1.0}
  fusion:                        # situation three: beating, then an apologising handshake at 60 s
    condition: three
    duration_s: 120
    seed: 33
    disturbance_bound_nm: 1.3
    trajectories:
      - [{amplitude_rad: 0.4, omega_rad_s: pi/25}, {amplitude_rad: pi/8, omega_rad_s: pi/15}]
      - [{amplitude_rad: 0.8, omega_rad_s: pi/20}, {amplitude_rad: -pi/10, omega_rad_s: pi/30}]
    handshakes:
      - {start_s: 60, end_s: 68, amplitude_nm: 0.3, ramp_s: 1.0, freq_min_hz: 1.0, freq_max_hz: 2.0}
    pulses:
      - {start_s: 20, end_s: 59.6, interval_s: 0.4, width_s: 0.03, amplitude_nm: 1.3, amplitude_min_frac: 0.5}
