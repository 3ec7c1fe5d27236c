# The module family ("modular robustness"): the joint modules a
# user can assemble into an arm, and the arms (members) that mrm-lab sweep
# runs. The same controller and the same conditions.yaml gains must work on
# every member. This is the one description; tools/gen_family.py
# writes one complete bench file per member next to it (<name>.yaml,
# committed, checked up to date by the ctest family.generated):
#   python3 tools/gen_family.py            # rewrite config/family/*.yaml
#   build/mrm-lab sweep --family config/family --check
# Units are in the key names. The generator refuses a member whose static
# gravity torque at any motor (arm stretched horizontally: the worst case of
# any trajectory) exceeds gravity_limit_frac of tau_max (conditions.yaml).

template: ../bench_2joint.yaml      # bench, safety, plant and sensors sections are copied from it
conditions_file: ../conditions.yaml # every member uses the same Table 1 gains ...
situations_file: ../situations.yaml # ... and the same Table 2 situations
gravity_limit_frac: 0.6
substeps_per_cycle:                 # integrator steps per 1 ms control period
  rigid: 10                         # RK4: the stiction zone at +30 % friction stays stable even on
                                    # the rotor alone (the generator checks it)
  spring: 4                         # ROS2, implicit in the spring and the rotor friction: 4 steps
                                    # agree with RK4 at 1000 over 2e3-5e4 Nm/rad, damping 0.02-0.2
                                    # (tests/sim_bus/spring_rosenbrock_test.cc; RK4 took 100)
integrator:                         # plant.integrator of each sensor's members
  rigid: rk4
  spring: rosenbrock2
# Which of a situation's two trajectories each joint follows, and its scale,
# by position in the chain (as config/chain_6joint.yaml: outer joints move less).
trajectory_of_joint: [1, 2, 1, 2, 1, 2, 1]
trajectory_scale: [1.0, 1.0, 0.6, 0.6, 0.4, 0.4, 0.4]

# Module types. Every module has the same motor, gear and torque sensor, so
# the same controller estimates (Table 1, motor side). A member names a type,
# or a scaled variant of it: {type: T, mass_kg: M, length_m: L} keeps the
# shape (the centre of mass scales with L, the inertia with M L^2).
# A module may turn 90 degrees from the previous one: `axis: perpendicular`
# (the bench files' joints[].axis; parallel, the default, is not written).
# The gravity check above stays the planar arm stretched out: an upper bound.
modules:
  base:                             # the bench's first module (bench_2joint.yaml joints[0])
    from_template_joint: 1
  outer:                            # the bench's second module (joints[1])
    from_template_joint: 2
  light_end:                        # a light end module
    link_mass_kg: 0.6
    link_length_m: 0.12
    link_com_m: 0.06
    link_inertia_kgm2: 0.0012
    rotor_inertia_kgm2: 1.2e-5
    gear_ratio: 100
    controller:
      bf_hat_nms_per_rad: 12.0e-3
      fc_hat_nm: 30.0e-3
      fs_hat_nm: 40.0e-3
      ftau_hat_s2_per_rad2: 20.0

# True friction, against each module's controller estimates. The ripple
# (fq_*) and the stiction smoothing are the template's joint 1 values.
friction:
  bench:                            # the bench's: bf +8 %, fc +13 %, fs -10 %, ftau +10 %
    from_template_joint: 1
  high:                             # bf, fc, fs, ftau 30 % above the estimates
    scale: 1.3
  low:                              # 30 % below
    scale: 0.7
  x0_5:                             # half the estimates (a warm joint against cold estimates)
    scale: 0.5
  x1_6:                             # 60 % above (a cold joint against warm estimates)
    scale: 1.6

# Members. Defaults: mass_scale 1 (every link's mass and inertia), friction
# bench (or one profile per joint), disturbance A (a link torque the sensor
# sees, gain 1) or B (unmeasured, in the motor equation, at the
# link-equivalent scale: gain 1/gear_ratio = 0.01), sensor rigid or spring.
# A spring sensor is the template's (1.0e4 Nm/rad, damping 0.07, link encoder)
# or its module's own declaration, which the plant gets too: {model: spring,
# stiffness_nm_per_rad: 2e3-5e4, damping_ratio: 0.02-0.2, position_sensors:
# link | motor | both} (the range the elastic loop analysis spans).
# friction_drift: {scale_start, scale_end, ramp_s}: the true friction times a
# scale ramped over the run (plant.friction_scale_*), each end 0.5-1.6.
members:
  - name: j2_heavy_fric_high
    about: the bench's two modules, links 1.6x heavier, true friction 30 % above the estimates
    modules: [base, outer]
    mass_scale: 1.6
    friction: high
  - name: j2_light_fric_low
    about: the bench's two modules, links 0.6x as heavy, true friction 30 % below the estimates
    modules: [base, outer]
    mass_scale: 0.6
    friction: low
  - name: j2_fric_x0_5
    about: the 2-joint bench, true friction half the estimates
    modules: [base, outer]
    friction: x0_5
  - name: j2_fric_x1_6
    about: the 2-joint bench, true friction 1.6 times the estimates
    modules: [base, outer]
    friction: x1_6
  - name: j2_mode_b
    about: the 2-joint bench under disturbance mode B at the link-equivalent scale
    modules: [base, outer]
    disturbance: B
  - name: j2_spring
    about: the 2-joint bench with the stiff-spring torque sensor
    modules: [base, outer]
    sensor: spring
  - name: j3_light_end
    about: "the 3-joint arm: the 2-joint bench plus a light 0.6 kg end module"
    modules: [base, outer, light_end]
  - name: j3_light_end_mode_b
    about: the 3-joint arm under disturbance mode B at the link-equivalent scale
    modules: [base, outer, light_end]
    disturbance: B
  - name: j3_heavy_fric_low
    about: base and two outer modules, links 1.6x heavier, true friction 30 % below the estimates
    modules: [base, outer, outer]
    mass_scale: 1.6
    friction: low
  - name: j4_mixed_fric
    about: four modules, true friction alternately 30 % above and below the estimates
    modules: [base, outer, {type: outer, mass_kg: 1.0, length_m: 0.2}, light_end]
    friction: [high, low, high, low]
  - name: j5_heavy_fric_high
    about: five modules, links 1.2x heavier, true friction 30 % above the estimates
    modules:
      - base
      - outer
      - {type: outer, mass_kg: 1.0, length_m: 0.2}
      - {type: outer, mass_kg: 0.8, length_m: 0.15}
      - light_end
    mass_scale: 1.2
    friction: high
  - name: j6_chain
    about: a 6-joint chain like config/chain_6joint.yaml (shorter, lighter outer links)
    modules: &chain6
      - {type: base, mass_kg: 1.5, length_m: 0.2}
      - {type: outer, mass_kg: 1.2, length_m: 0.2}
      - {type: outer, mass_kg: 1.0, length_m: 0.18}
      - {type: outer, mass_kg: 0.8, length_m: 0.15}
      - light_end
      - {type: light_end, mass_kg: 0.4, length_m: 0.1}
  - name: j6_chain_mode_b
    about: the 6-joint chain under disturbance mode B at the link-equivalent scale
    modules: *chain6
    disturbance: B
  - name: j7_chain_fric_low
    about: a 7-joint chain, true friction 30 % below the estimates
    modules:
      - {type: base, mass_kg: 1.5, length_m: 0.2}
      - {type: outer, mass_kg: 1.2, length_m: 0.2}
      - {type: outer, mass_kg: 1.0, length_m: 0.18}
      - {type: outer, mass_kg: 0.8, length_m: 0.15}
      - light_end
      - {type: light_end, mass_kg: 0.4, length_m: 0.1}
      - {type: light_end, mass_kg: 0.3, length_m: 0.08}
    friction: low
  - name: j2_fric_ramp
    about: the 2-joint bench, its true friction ramped from 0.5x to 1.6x the estimates over the run
    modules: [base, outer]
    friction: bench
    friction_drift: {scale_start: 0.5, scale_end: 1.6, ramp_s: 120.0}
  - name: j3_spring_motor
    about: "the 3-joint arm with elastic torque sensors of 8e3 Nm/rad, damping 0.05, motor encoders"
    modules: [base, outer, light_end]
    sensor: {model: spring, stiffness_nm_per_rad: 8000.0, damping_ratio: 0.05, position_sensors: motor}
  - name: j5_spring_spatial
    about: "five modules on alternating axes, elastic sensors of 2e4 Nm/rad, damping 0.1, both encoders"
    modules:
      - base
      - {type: outer, axis: perpendicular}
      - {type: outer, mass_kg: 1.0, length_m: 0.2}
      - {type: outer, mass_kg: 0.8, length_m: 0.15, axis: perpendicular}
      - light_end
    sensor: {model: spring, stiffness_nm_per_rad: 20000.0, damping_ratio: 0.1, position_sensors: both}
  - name: j7_spring_spatial
    about: "a 7-joint chain on alternating axes, elastic sensors of 4e4 Nm/rad, damping 0.03, motor encoders"
    modules:
      - {type: base, mass_kg: 1.5, length_m: 0.2}
      - {type: outer, mass_kg: 1.2, length_m: 0.2, axis: perpendicular}
      - {type: outer, mass_kg: 1.0, length_m: 0.18}
      - {type: outer, mass_kg: 0.8, length_m: 0.15, axis: perpendicular}
      - light_end
      - {type: light_end, mass_kg: 0.4, length_m: 0.1, axis: perpendicular}
      - {type: light_end, mass_kg: 0.3, length_m: 0.08}
    sensor: {model: spring, stiffness_nm_per_rad: 40000.0, damping_ratio: 0.03, position_sensors: motor}
  - name: j4_spring_link_spatial
    about: "four modules on alternating axes, elastic sensors of 2e4 Nm/rad, damping 0.07, link encoders only"
    modules:
      - base
      - {type: outer, axis: perpendicular}
      - {type: outer, mass_kg: 1.0, length_m: 0.2}
      - {type: light_end, axis: perpendicular}
    sensor: {model: spring, stiffness_nm_per_rad: 20000.0, damping_ratio: 0.07, position_sensors: link}
  - name: j3_spring_soft_heavy
    about: "base and two outer modules, links 1.6x heavier, soft elastic sensors of 3e3 Nm/rad, damping 0.1, motor encoders"
    modules: [base, outer, outer]
    mass_scale: 1.6
    sensor: {model: spring, stiffness_nm_per_rad: 3000.0, damping_ratio: 0.1, position_sensors: motor}
