// SPDX-License-Identifier: Apache-2.0
// The arm stepped by MuJoCo as a user of it would: the model of mjcf.h, the
// motor torques held over each control period (link side gamma tau, as the
// plant's zero-order hold), and the plant's true friction at the rotor
// (sim::Plant::friction, Stribeck + viscous + ripple at the link-equivalent
// rotor velocity) added as a passive force -gamma f(qd, q) through MuJoCo's
// mjcb_passive, so every stage of its integrator sees it. MuJoCo's own
// frictionloss/damping are not the plant's law. The rotors as mjcf.h says
// (armature on the diagonal). Not thread-safe: mjcb_passive is global.
#pragma once

#include <memory>
#include <string>

#include "mujoco_peer/mjcf.h"
#include "sim_bus/plant_params.h"

struct mjData_;
typedef struct mjData_ mjData;

namespace mrm::mujoco_peer {

class MujocoArm {
 public:
  // nullptr with *error when MuJoCo refuses the model.
  static std::unique_ptr<MujocoArm> create(const sim::PlantParams& p, const MjcfOptions& options,
                                           std::string* error);
  ~MujocoArm();
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  void reset(const double* q0, const double* qd0);
  // One control period h: motor torques tau (motor side, p.n of them) held;
  // h / timestep MuJoCo steps (rounded).
  void advance(const double* tau, double h);
  const double* q() const;
  const double* qd() const;
  const mjModel* model() const { return m_; }

 private:
  MujocoArm(const sim::PlantParams& p, mjModel* m);
  static void passive(const mjModel* m, mjData* d);

  sim::PlantParams p_;
  mjModel* m_;
  mjData* d_;
};

}  // namespace mrm::mujoco_peer
