// SPDX-License-Identifier: Apache-2.0
// The simulated plant against independent computations: energy of the
// conservative chain, the rigid sensor torque of one joint in closed form,
// static gravity of the 2-joint bench, the stiff spring tending to the rigid
// sensor, the n = 6 mass matrix, the closed-form 2-joint path against the
// generic chain, determinism, the plant's elementary functions against libm,
// and the disturbance lookup against a brute-force sum.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

#include "sim_bus/chain_dynamics.h"
#include "sim_bus/disturbance.h"
#include "sim_bus/plant.h"

namespace mrm::sim {
namespace {

constexpr double kH = 1e-3;
constexpr double kPi = 3.14159265358979323846;
const auto kNoContact = [](double, int) { return 0.0; };

// The 2-joint bench of config/bench_2joint.yaml.
PlantParams bench_params() {
  PlantParams p;
  p.n = 2;
  p.joints[0].link_mass_kg = 2.0;
  p.joints[0].link_length_m = 0.25;
  p.joints[0].link_com_m = 0.14;
  p.joints[0].link_inertia_kgm2 = 0.012;
  p.joints[1].link_mass_kg = 1.2;
  p.joints[1].link_length_m = 0.25;
  p.joints[1].link_com_m = 0.12;
  p.joints[1].link_inertia_kgm2 = 0.007;
  return p;
}

void no_friction(PlantParams* p) {
  for (int i = 0; i < p->n; ++i) {
    TrueFriction& f = p->joints[i].friction;
    f.bf_nms_per_rad = f.fc_nm = f.fs_nm = f.fq_amplitude_nm = 0.0;
  }
}

VecN vec(std::initializer_list<double> v) {
  VecN x(static_cast<int>(v.size()));
  int i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

// R = sum_i Im a_i a_i^T, a_i = gamma_i e_i + sum_{j<i} e_j (link coordinates).
MatN rotor_matrix(const PlantParams& p) {
  MatN r = MatN::Zero(p.n, p.n);
  for (int i = 0; i < p.n; ++i) {
    VecN a = VecN::Zero(p.n);
    for (int j = 0; j < i; ++j) a[j] = 1.0;
    a[i] = p.joints[i].gear_ratio;
    r += p.joints[i].rotor_inertia_kgm2 * a * a.transpose();
  }
  return r;
}

// Kinetic (+ spring) energy from the definitions of plant.h's header comment.
double energy(const PlantParams& p, const PlantState& s) {
  ChainTerms links;
  chain_terms(p, s.q, s.qd, &links);
  double e = 0.5 * s.qd.dot(links.mass * s.qd);
  double prior = 0.0;  // sum_{j<i} qd_j
  for (int i = 0; i < p.n; ++i) {
    const JointPlantParams& j = p.joints[i];
    const double w = j.gear_ratio * s.thetad[i] + prior;
    e += 0.5 * j.rotor_inertia_kgm2 * w * w;
    prior += s.qd[i];
    if (p.sensor_model == SensorModel::kSpring) {
      const double d = s.theta[i] - s.q[i];
      e += 0.5 * p.spring_stiffness_nm_per_rad * d * d;
    }
  }
  return e;
}

double conserved_drift(PlantParams p, const VecN& q0, const VecN& qd0, double seconds) {
  no_friction(&p);
  p.gravity_m_s2 = 0.0;
  Plant plant(p);
  plant.reset(q0, qd0);
  const double e0 = energy(p, plant.state());
  const VecN tau = VecN::Zero(p.n);
  double worst = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / kH)); ++k) {
    plant.advance(tau, kH, k * kH, kNoContact);
    worst = std::fmax(worst, std::fabs(energy(p, plant.state()) - e0) / e0);
  }
  return worst;
}

TEST(PlantPhysics, EnergyConservedTwoJointRigid) {
  // Fast enough that the velocity products matter: |qd| up to 3 rad/s.
  EXPECT_LT(conserved_drift(bench_params(), vec({0.3, -0.5}), vec({2.0, -3.0}), 1.0), 1e-10);
}

TEST(PlantPhysics, EnergyConservedSixJointRigid) {
  PlantParams p;
  p.n = 6;
  VecN q0(6), qd0(6);
  for (int i = 0; i < 6; ++i) {
    q0[i] = 0.2 * (i + 1) - 0.5;
    qd0[i] = (i % 2 ? -1.0 : 1.5) / (i + 1);
  }
  EXPECT_LT(conserved_drift(p, q0, qd0, 1.0), 1e-10);
}

TEST(PlantPhysics, EnergyConservedSpringUndamped) {
  PlantParams p = bench_params();
  p.sensor_model = SensorModel::kSpring;
  p.spring_damping_ratio = 0.0;
  p.substeps_per_cycle = 100;  // 1e-5 s against a ~290 rad/s spring mode
  EXPECT_LT(conserved_drift(p, vec({0.3, -0.5}), vec({1.0, -1.5}), 1.0), 1e-9);
}

// n = 1 under a constant torque, no friction, no gravity:
// qdd = gamma tau / (I + m lc^2 + Im gamma^2), sensor = (I + m lc^2) qdd.
TEST(PlantPhysics, RigidSensorTorqueOneJoint) {
  PlantParams p;
  p.n = 1;
  JointPlantParams& j = p.joints[0];
  j.link_mass_kg = 1.7;
  j.link_com_m = 0.13;
  j.link_inertia_kgm2 = 0.011;
  j.rotor_inertia_kgm2 = 1.2e-5;
  j.gear_ratio = 100.0;
  no_friction(&p);
  p.gravity_m_s2 = 0.0;
  Plant plant(p);
  plant.reset(vec({0.4}), vec({0.0}));
  const double tau = 0.1;
  const double link = j.link_inertia_kgm2 + j.link_mass_kg * j.link_com_m * j.link_com_m;
  const double qdd =
      j.gear_ratio * tau / (link + j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio);
  const double t_end = 0.05;
  for (int k = 0; k < 50; ++k) plant.advance(vec({tau}), kH, k * kH, kNoContact);
  EXPECT_NEAR(plant.sensor_torque()[0], link * qdd, 1e-12 * link * qdd);
  // Also gamma (tau - f) minus the rotor term Im gamma^2 qdd.
  EXPECT_NEAR(plant.sensor_torque()[0],
              j.gear_ratio * tau - j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio * qdd, 1e-12);
  EXPECT_NEAR(plant.state().qd[0], qdd * t_end, 1e-12 * qdd * t_end);
  EXPECT_NEAR(plant.state().q[0], 0.4 + 0.5 * qdd * t_end * t_end, 1e-12);
}

TEST(PlantPhysics, StaticGravityTwoJoint) {
  const PlantParams p = bench_params();
  const JointPlantParams &a = p.joints[0], &b = p.joints[1];
  const double g = p.gravity_m_s2;
  // Both links horizontal: joint 1 carries link 2's whole moment, m2 g (l1 + lc2),
  // i.e. (m1 lc1 + m2 l1) g plus joint 2's m2 lc2 g.
  const double g2 = b.link_mass_kg * b.link_com_m * g;
  const double g1 = (a.link_mass_kg * a.link_com_m + b.link_mass_kg * a.link_length_m) * g + g2;
  ChainTerms links;
  chain_terms(p, VecN::Zero(2), VecN::Zero(2), &links);
  EXPECT_NEAR(links.bias[0], g1, 1e-12);
  EXPECT_NEAR(links.bias[1], g2, 1e-12);
  // Held still by the motors: the sensor reads the gravity torque, nothing moves.
  Plant plant(p);
  plant.reset(VecN::Zero(2), VecN::Zero(2));
  const VecN hold = vec({g1 / a.gear_ratio, g2 / b.gear_ratio});
  for (int k = 0; k < 100; ++k) plant.advance(hold, kH, k * kH, kNoContact);
  EXPECT_NEAR(plant.sensor_torque()[0], g1, 1e-9);
  EXPECT_NEAR(plant.sensor_torque()[1], g2, 1e-9);
  EXPECT_NEAR(plant.state().q[0], 0.0, 1e-12);
  EXPECT_NEAR(plant.state().q[1], 0.0, 1e-12);
}

// Spring sensor with stiffness k against the rigid one: q and the sensor
// torque after 0.2 s of a constant torque from rest.
struct SpringGap {
  double q, torque;
};
SpringGap spring_gap(double stiffness) {
  PlantParams rigid = bench_params();
  rigid.substeps_per_cycle = 200;
  PlantParams spring = rigid;
  spring.sensor_model = SensorModel::kSpring;
  spring.spring_stiffness_nm_per_rad = stiffness;
  spring.spring_damping_ratio = 0.7;  // the spring's own transient dies out
  Plant a(rigid), b(spring);
  const VecN q0 = vec({0.2, -0.3}), tau = vec({0.08, 0.03});
  a.reset(q0, VecN::Zero(2));
  b.reset(q0, VecN::Zero(2));
  for (int k = 0; k < 200; ++k) {
    a.advance(tau, kH, k * kH, kNoContact);
    b.advance(tau, kH, k * kH, kNoContact);
  }
  SpringGap gap{0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    gap.q = std::fmax(gap.q, std::fabs(a.state().q[i] - b.state().q[i]));
    gap.torque = std::fmax(gap.torque, std::fabs(a.sensor_torque()[i] - b.sensor_torque()[i]));
  }
  return gap;
}

TEST(PlantPhysics, StiffSpringTendsToRigid) {
  const SpringGap soft = spring_gap(1e5), stiff = spring_gap(1e7);
  EXPECT_LT(stiff.q, 0.05 * soft.q);
  EXPECT_LT(stiff.q, 1e-6);
  EXPECT_LT(stiff.torque, 0.2 * soft.torque);
  EXPECT_LT(stiff.torque, 0.02);
}

// ROS2 (PlantParams::Integrator::kRosenbrock2) against RK4 at 400 steps per period,
// open loop, 0.5 s of a torque that swings the joints through zero velocity (the
// stiction zone, where RK4 at few steps is unstable), on the 2-joint closed form and
// the 6-joint chain path: second order (doubling the steps cuts the gap by well over
// 2). Not as accurate per step as RK4 where RK4 is stable: measured 2026-12-15,
// max |q| gap 5.9e-5 rad (2 joints) and 8.8e-4 rad (6) at 2 steps, against 4.8e-9 and
// 3.8e-8 for RK4 at 10 (printed). The bench's criterion is the closed loop's metrics
// (substep_convergence_test.cc), which this open-loop drift does not move.
double ros2_gap(int n, int steps, PlantParams::Integrator integrator) {
  PlantParams p = bench_params();
  p.n = n;
  for (int i = 2; i < n; ++i) p.joints[i] = p.joints[1];
  PlantParams ros2 = p;
  ros2.integrator = integrator;
  ros2.substeps_per_cycle = steps;
  p.substeps_per_cycle = 400;
  Plant a(p), b(ros2);
  VecN q0 = VecN::Zero(n), tau = VecN::Zero(n);
  for (int i = 0; i < n; ++i) q0[i] = 0.1 * (i + 1);
  a.reset(q0, VecN::Zero(n));
  b.reset(q0, VecN::Zero(n));
  double gap = 0.0;
  for (int k = 0; k < 500; ++k) {
    for (int i = 0; i < n; ++i) tau[i] = 0.08 * std::sin(2.0 * kPi * (k * kH) / 0.25 + i);
    a.advance(tau, kH, k * kH, kNoContact);
    b.advance(tau, kH, k * kH, kNoContact);
    for (int i = 0; i < n; ++i) gap = std::fmax(gap, std::fabs(a.state().q[i] - b.state().q[i]));
  }
  return gap;
}

TEST(PlantPhysics, Rosenbrock2AgreesWithFineRk4AndIsSecondOrder) {
  using I = PlantParams::Integrator;
  for (int n : {2, 6}) {
    const double g2 = ros2_gap(n, 2, I::kRosenbrock2), g4 = ros2_gap(n, 4, I::kRosenbrock2);
    const double rk4 = ros2_gap(n, 10, I::kRk4);
    std::printf("%d joints: ROS2 2 steps %.3g, 4 steps %.3g; RK4 10 steps %.3g rad\n", n, g2, g4,
                rk4);
    EXPECT_LT(g4, 0.4 * g2) << n << " joints: " << g2 << " -> " << g4;
  }
}

TEST(PlantPhysics, SixJointMassMatrixSymmetricPositiveDefinite) {
  PlantParams p;
  p.n = 6;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 50; ++trial) {
    VecN q(6), qd(6);
    for (int i = 0; i < 6; ++i) {
      q[i] = u(rng);
      qd[i] = u(rng);
    }
    ChainTerms links;
    chain_terms(p, q, qd, &links);
    ASSERT_EQ(links.mass.rows(), 6);
    ASSERT_EQ(links.mass.cols(), 6);
    EXPECT_LT((links.mass - links.mass.transpose()).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::SelfAdjointEigenSolver<MatN> eig(links.mass);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    const MatN m = links.mass + rotor_matrix(p);
    EXPECT_EQ(m.llt().info(), Eigen::Success);
  }
}

// The closed-form 2-joint path against the generic chain + R + LLT, through
// the sensor torque gamma (tau - f) - Im gamma (gamma qdd_i + sum_{j<i} qdd_j).
TEST(PlantPhysics, ClosedFormTwoJointMatchesGenericChain) {
  const PlantParams p = bench_params();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (DisturbanceMode mode : {DisturbanceMode::kA, DisturbanceMode::kB}) {
    PlantParams pm = p;
    pm.disturbance_mode = mode;
    Plant plant(pm);
    for (int trial = 0; trial < 200; ++trial) {
      const VecN q = vec({3.0 * u(rng), 3.0 * u(rng)}), qd = vec({0.5 * u(rng), 0.02 * u(rng)});
      const VecN tau = vec({0.5 * u(rng), 0.5 * u(rng)}), dist = vec({u(rng), u(rng)});
      plant.reset(q, qd);
      plant.resample_sensor(tau, dist);
      ChainTerms links;
      chain_terms(pm, q, qd, &links);
      const MatN m = links.mass + rotor_matrix(pm);
      VecN drive(2), rhs(2);
      for (int i = 0; i < 2; ++i) {
        const double d_b = mode == DisturbanceMode::kB ? dist[i] : 0.0;
        const double d_a = mode == DisturbanceMode::kA ? dist[i] : 0.0;
        drive[i] = pm.joints[i].gear_ratio *
                   (tau[i] - Plant::friction(pm.joints[i].friction, qd[i], q[i]) - d_b);
        rhs[i] = drive[i] - links.bias[i] + d_a;
      }
      const VecN qdd = m.llt().solve(rhs);
      double prior = 0.0;
      for (int i = 0; i < 2; ++i) {
        const JointPlantParams& j = pm.joints[i];
        const double expected =
            drive[i] - j.rotor_inertia_kgm2 * j.gear_ratio * (j.gear_ratio * qdd[i] + prior);
        prior += qdd[i];
        EXPECT_NEAR(plant.sensor_torque()[i], expected, 1e-12 * (1.0 + std::fabs(expected)));
      }
    }
  }
}

TEST(PlantPhysics, SameInputsSameBits) {
  PlantParams p = bench_params();
  Plant a(p), b(p);
  const VecN q0 = vec({0.1, -0.2}), qd0 = vec({0.05, 0.0});
  a.reset(q0, qd0);
  b.reset(q0, qd0);
  auto contact = [](double t, int i) { return 0.3 * std::sin(7.0 * t + i); };
  for (int k = 0; k < 2000; ++k) {
    const VecN tau = vec({0.02 * std::sin(k * 0.01), -0.01 * std::cos(k * 0.013)});
    a.advance(tau, kH, k * kH, contact);
    b.advance(tau, kH, k * kH, contact);
  }
  EXPECT_EQ(std::memcmp(a.state().q.data(), b.state().q.data(), 2 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.state().qd.data(), b.state().qd.data(), 2 * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.sensor_torque().data(), b.sensor_torque().data(), 2 * sizeof(double)), 0);
}

// The ROS2 step takes its start's terms from the sensor's evaluation at the
// end of the last period (plant.h, RigidTerms). A reset moves the state
// without a period: a plant reset mid-run must go on exactly as a fresh plant
// reset to the same state, bit for bit, or the kept terms were stale.
// ROS2 plants of the three rigid paths: the 2-joint closed form, the planar
// chain (chain_terms), the general axes (arm_terms).
std::vector<PlantParams> ros2_plants(int substeps) {
  std::vector<PlantParams> out;
  for (int n : {2, 6, 3}) {
    PlantParams p = bench_params();
    p.n = n;
    for (int i = 2; i < n; ++i) p.joints[i] = p.joints[1];
    if (n == 3) p.joints[1].axis = JointAxis::kPerpendicular;
    p.integrator = PlantParams::Integrator::kRosenbrock2;
    p.substeps_per_cycle = substeps;
    out.push_back(p);
  }
  return out;
}

TEST(PlantPhysics, ResetForgetsTheKeptStartTerms) {
  for (const PlantParams& p : ros2_plants(2)) {
    const int n = p.n;
    Plant used(p), fresh(p);
    VecN q0(n), qd0(n), q1(n), qd1(n), tau(n);
    for (int i = 0; i < n; ++i) {
      q0[i] = 0.3 - 0.1 * i;
      qd0[i] = 0.5;
      q1[i] = -0.2 + 0.15 * i;
      qd1[i] = -0.3 + 0.1 * i;
      tau[i] = 0.01 * (i + 1);
    }
    used.reset(q0, qd0);
    for (int k = 0; k < 50; ++k) used.advance(tau, kH, k * kH, kNoContact);
    used.reset(q1, qd1);
    fresh.reset(q1, qd1);
    for (int k = 0; k < 50; ++k) {
      used.advance(tau, kH, k * kH, kNoContact);
      fresh.advance(tau, kH, k * kH, kNoContact);
    }
    const size_t bytes = n * sizeof(double);
    EXPECT_EQ(std::memcmp(used.state().q.data(), fresh.state().q.data(), bytes), 0) << n;
    EXPECT_EQ(std::memcmp(used.state().qd.data(), fresh.state().qd.data(), bytes), 0) << n;
    EXPECT_EQ(std::memcmp(used.sensor_torque().data(), fresh.sensor_torque().data(), bytes), 0)
        << n;
  }
}

// Each ROS2 step leaves x_ where its kept start terms no longer hold. A plant
// stepping twice a period must equal, bit for bit, one stepping once over each
// half period (whose second step starts from terms computed afresh at the
// half), or a step used terms of a state it had left.
TEST(PlantPhysics, TwoStepsAPeriodEqualOneStepAHalfPeriod) {
  for (const PlantParams& p : ros2_plants(2)) {
    const int n = p.n;
    PlantParams half_p = p;
    half_p.substeps_per_cycle = 1;
    Plant two(p), half(half_p);
    VecN q0(n), qd0(n), tau(n);
    for (int i = 0; i < n; ++i) {
      q0[i] = 0.3 - 0.1 * i;
      qd0[i] = 0.4 - 0.2 * i;
      tau[i] = 0.01 * (i + 1);
    }
    two.reset(q0, qd0);
    half.reset(q0, qd0);
    for (int k = 0; k < 50; ++k) {
      two.advance(tau, kH, k * kH, kNoContact);
      half.advance(tau, kH / 2, k * kH, kNoContact);
      half.advance(tau, kH / 2, k * kH + kH / 2, kNoContact);
    }
    const size_t bytes = n * sizeof(double);
    EXPECT_EQ(std::memcmp(two.state().q.data(), half.state().q.data(), bytes), 0) << n;
    EXPECT_EQ(std::memcmp(two.state().qd.data(), half.state().qd.data(), bytes), 0) << n;
  }
}

double ulp_distance(double a, double b) {
  if (a == b) return 0.0;
  return std::fabs(a - b) / std::fabs(std::nextafter(b, 2.0 * b + 1.0) - b);
}

TEST(PlantMath, AgreesWithLibm) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double e = 0, m = 0, t = 0, t_abs = 0, s = 0;
  for (int i = 0; i < 300000; ++i) {
    const double scale = (i % 3 == 0) ? 700.0 : (i % 3 == 1 ? 5.0 : 1e-4);
    const double x = scale * u(rng);
    e = std::fmax(e, ulp_distance(plant_math::exp(x), std::exp(x)));
    m = std::fmax(m, ulp_distance(plant_math::expm1(x), std::expm1(x)));
    const double y = (i % 2 ? 25.0 : 1e-3) * u(rng);
    t = std::fmax(t, ulp_distance(plant_math::tanh(y), std::tanh(y)));
    t_abs = std::fmax(t_abs, std::fabs(plant_math::tanh(y) - std::tanh(y)));
    const double z = (i % 2 ? 100.0 : 1.0) * u(rng);
    double sn, cs;
    plant_math::sincos(z, &sn, &cs);
    s = std::fmax(s, std::fmax(std::fabs(sn - std::sin(z)), std::fabs(cs - std::cos(z))));
    s = std::fmax(s, std::fabs(plant_math::sin(z) - std::sin(z)));
  }
  EXPECT_LE(e, 2.0);
  EXPECT_LE(m, 3.0);
  EXPECT_LE(t, 4.0);
  EXPECT_LE(t_abs, 3e-16);
  EXPECT_LE(s, 2.3e-16);
  EXPECT_EQ(plant_math::tanh(0.0), 0.0);
  EXPECT_TRUE(std::signbit(plant_math::tanh(-0.0)));
  EXPECT_EQ(plant_math::tanh(40.0), 1.0);
  EXPECT_EQ(plant_math::tanh(-40.0), -1.0);
  EXPECT_TRUE(std::isnan(plant_math::tanh(NAN)));
  EXPECT_TRUE(std::isnan(plant_math::exp(NAN)));
  EXPECT_EQ(plant_math::exp(-1000.0), 0.0);
  EXPECT_DOUBLE_EQ(plant_math::sin(1000.0), std::sin(1000.0));  // libm beyond the fast range
}

// The O(1) lookup against the definition: the sum over every active event.
TEST(Disturbance, LookupMatchesBruteForce) {
  std::vector<HandshakeSpec> hs = {{20.0, 28.0, 0.3, 1.0, 1.0, 2.0},
                                   {60.0, 68.0, 0.3, 1.0, 1.0, 2.0},
                                   {64.0, 70.0, 0.2, 0.5, 1.0, 2.0}};
  std::vector<PulseTrainSpec> ps = {{20.0, 59.6, 0.4, 0.03, 1.3, 0.5},
                                    {30.0, 30.0, 1.0, 0.03, 2.2, 1.0},
                                    {90.0, 90.0, 1.0, 0.03, 2.2, 1.0},
                                    {61.0, 61.5, 0.05, 0.03, 1.0, 0.5}};
  DisturbanceProfile prof(hs, ps, 33);
  DisturbanceProfile single({}, {{30.0, 30.0, 1.0, 0.03, 2.2, 1.0}}, 1);
  const auto& ev = prof.events();
  auto reference = [&](double t) {
    double d = 0.0;
    for (size_t k = ev.size(); k-- > 0;) {
      const DisturbanceEvent& e = ev[k];
      if (t < e.start_s || t > e.end_s) continue;
      const double tau = t - e.start_s;
      if (e.kind == DisturbanceEvent::kPulse) {
        d += e.amplitude_nm * std::sin(M_PI * tau / (e.end_s - e.start_s));
      } else {
        auto smooth = [](double x) { return x <= 0 ? 0.0 : x >= 1 ? 1.0 : x * x * (3 - 2 * x); };
        const double env = smooth(tau / e.ramp_s) * smooth((e.end_s - t) / e.ramp_s);
        d += e.amplitude_nm * env *
             (0.8 * std::sin(2.0 * M_PI * e.f1_hz * tau) +
              0.2 * std::sin(2.0 * M_PI * e.f2_hz * tau + e.phase2_rad));
      }
    }
    return d;
  };
  int active = 0;
  for (int k = 0; k <= 1200000; ++k) {
    const double t = k * 1e-4;
    const double d = prof(t);
    EXPECT_EQ(d, reference(t)) << "t = " << t;
    if (d != 0.0) ++active;
  }
  EXPECT_NEAR(single(30.015), 2.2, 1e-12);
  EXPECT_GT(active, 100000);
  EXPECT_EQ(single(29.999), 0.0);
  EXPECT_EQ(single(30.031), 0.0);
  EXPECT_EQ(DisturbanceProfile()(1.0), 0.0);
}

}  // namespace
}  // namespace mrm::sim
