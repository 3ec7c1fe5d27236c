// SPDX-License-Identifier: Apache-2.0
// The plant's whole step (sim_bus/plant.h: dynamics, friction at the rotor,
// the torque held over the period, the integrator) against MuJoCo stepping
// the model mujoco_peer/ writes, under the same motor torques
// (mujoco_peer/peer_run.h). With rotor inertia 0 the two models are the same
// physics (MuJoCo's armature and eq. (1)'s coupling both vanish), so the
// trajectories must agree to the integrators' error; with the rotors they
// differ by the coupling MuJoCo lacks, which must show.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mujoco_peer/peer_run.h"

namespace mrm::sim {
namespace {

using mujoco_peer::max_deviation;
using mujoco_peer::Trajectory;

constexpr double kPeriod = 1e-3;
constexpr int kPeriods = 500;       // 0.5 s
constexpr int kSteps = 50;          // RK4 steps a period, in both
constexpr double kAmplitude = 0.2;  // Nm at the motor

// A 3-joint arm (the bench's module) and the same with joint 2 perpendicular.
PlantParams arm(bool spatial, bool rotors) {
  PlantParams p;
  p.n = 3;
  for (int i = 0; i < p.n; ++i) {
    JointPlantParams& j = p.joints[i];
    j.link_mass_kg = 1.5 - 0.4 * i;
    j.link_length_m = 0.3 - 0.05 * i;
    j.link_com_m = 0.5 * j.link_length_m;
    j.link_inertia_kgm2 = 0.01;
    j.rotor_inertia_kgm2 = rotors ? 1.2e-5 : 0.0;
  }
  if (spatial) p.joints[1].axis = JointAxis::kPerpendicular;
  p.integrator = Integrator::kRk4;
  p.substeps_per_cycle = kSteps;
  return p;
}

double largest_angle(const Trajectory& t) {
  double m = 0.0;
  for (double q : t.q) m = std::fmax(m, std::fabs(q));
  return m;
}

void agree(bool spatial, const char* what) {
  for (bool rotors : {false, true}) {
    const PlantParams p = arm(spatial, rotors);
    mujoco_peer::MjcfOptions o;
    o.armature = true;
    o.integrator = "RK4";
    o.timestep_s = kPeriod / kSteps;
    std::string error;
    const Trajectory mj =
        mujoco_peer::mujoco_trajectory(p, o, kPeriod, kPeriods, kAmplitude, &error);
    ASSERT_FALSE(mj.q.empty()) << error;
    const Trajectory plant = mujoco_peer::plant_trajectory(p, kPeriod, kPeriods, kAmplitude);
    const double dev = max_deviation(plant, mj), size = largest_angle(plant);
    std::printf(
        "%s arm, %s: plant vs MuJoCo (RK4 x%d both) over 0.5 s: largest |q| "
        "difference %.2e rad (largest |q| %.3f rad)\n",
        what, rotors ? "rotors (MuJoCo: armature only)" : "no rotors", kSteps, dev, size);
    EXPECT_GT(size, 0.1);  // the arm moves
    if (rotors) {
      EXPECT_GT(dev, 1e-6);  // the coupling MuJoCo lacks shows
    } else {
      // The same integrator at the same step on the same physics: rounding
      // alone, grown over 500 periods (measured 2.9e-15 planar, 3.3e-14 spatial).
      EXPECT_LT(dev, 1e-11);
    }
  }
}

TEST(MujocoTrajectory, PlanarPlantStepMatchesMujocoWithoutRotors) { agree(false, "planar"); }

TEST(MujocoTrajectory, SpatialPlantStepMatchesMujocoWithoutRotors) { agree(true, "spatial"); }

}  // namespace
}  // namespace mrm::sim
