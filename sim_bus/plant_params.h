// Parameters of the simulated manipulator (docs/control-law.md, "A plant to
// simulate"): an n-joint serial chain of revolute joints, each joint a module
// with a rotor behind a reduction and a joint torque sensor. Joint 1 turns
// about a horizontal axis; each later joint's axis is either parallel to the
// previous one (all parallel: the planar chain in a vertical plane) or turned
// 90 degrees about the previous link (alternating axes, see JointAxis).
// These are the TRUE values; the controller only knows its estimates.
#pragma once

namespace mrm::sim {

constexpr int kMaxJoints = 8;

struct TrueFriction {  // motor side, evaluated at the link-equivalent rotor velocity
  double bf_nms_per_rad = 13e-3;
  double fc_nm = 34e-3;
  double fs_nm = 36e-3;
  double ftau_s2_per_rad2 = 22.0;
  double fq_amplitude_nm = 3e-3;   // position-dependent ripple fq = A sin(k q)
  double fq_wavenumber = 3.0;      // k [1/rad]
  double stiction_v_rad_s = 5e-3;  // sgn(v) smoothed as tanh(v / this)
};

// Joint i's axis relative to joint i-1's, in link i-1's frame (x along the
// link, z its joint axis, y = z x x: the direction the link's tip moves when
// its joint turns positive). kParallel: z_i = z_{i-1}. kPerpendicular: link
// i-1's frame turned -90 degrees about x, so z_i = y_{i-1} (and x_i = x_{i-1}
// at q_i = 0: the arm is straight along x at q = 0 in either case). Joint 1's
// axis is the base's z, horizontal (gravity -y); its own `axis` is not used.
enum class JointAxis { kParallel = 0, kPerpendicular = 1 };

struct JointPlantParams {
  JointAxis axis = JointAxis::kParallel;
  double link_mass_kg = 1.0;
  double link_length_m = 0.25;
  double link_com_m = 0.12;  // from the joint axis along the link
  // About the axis through the centre of mass parallel to the joint axis. A
  // slender rod: the same about the other transverse axis (the link's y), 0
  // about the link's own x (matters only when the axes are not all parallel).
  double link_inertia_kgm2 = 0.01;
  double rotor_inertia_kgm2 = 1.2e-5;
  double gear_ratio = 100.0;
  TrueFriction friction;
  double disturbance_gain = 1.0;  // share of the human-contact torque this joint sees
};

enum class SensorModel { kRigid = 0, kSpring = 1 };
enum class DisturbanceMode { kA = 0, kB = 1 };  // A: link side, sensed; B: motor eq., unsensed

struct SensorParams {
  double encoder_resolution_rad = 7.7e-6;
  double torque_bias_nm = 0.015;
  double torque_noise_sigma_nm = 0.01;
};

struct PlantParams {
  int n = 2;
  JointPlantParams joints[kMaxJoints];
  double gravity_m_s2 = 9.81;
  SensorModel sensor_model = SensorModel::kRigid;
  double spring_stiffness_nm_per_rad = 1e4;  // stiff-spring sensor variant
  double spring_damping_ratio = 0.07;
  // How the plant steps (plant.h): kRk4, classic Runge-Kutta; kRosenbrock2, the
  // two-stage Rosenbrock-W method ROS2, linearly implicit in the friction's stiff
  // velocity slope, so that far fewer steps stay stable in the stiction zone (rigid
  // sensor only: the spring's stiffness is not in its matrix).
  enum class Integrator { kRk4, kRosenbrock2 };
  Integrator integrator = Integrator::kRk4;
  int substeps_per_cycle = 10;  // integrator steps per control period
  DisturbanceMode disturbance_mode = DisturbanceMode::kA;
  SensorParams sensors;
};

}  // namespace mrm::sim
