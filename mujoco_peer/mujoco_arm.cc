// SPDX-License-Identifier: Apache-2.0
// MuJoCo stepping the arm with the plant's friction (mujoco_arm.h).
#include "mujoco_peer/mujoco_arm.h"

#include <mujoco/mujoco.h>

#include <cmath>

#include "sim_bus/plant.h"

namespace mrm::mujoco_peer {

namespace {
const sim::PlantParams* g_friction = nullptr;  // the arm advancing now (mjcb_passive is global)
}  // namespace

std::unique_ptr<MujocoArm> MujocoArm::create(const sim::PlantParams& p, const MjcfOptions& options,
                                             std::string* error) {
  mjModel* m = load_arm_model(p, options, error);
  if (!m) return nullptr;
  return std::unique_ptr<MujocoArm>(new MujocoArm(p, m));
}

MujocoArm::MujocoArm(const sim::PlantParams& p, mjModel* m) : p_(p), m_(m), d_(mj_makeData(m)) {}

MujocoArm::~MujocoArm() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void MujocoArm::reset(const double* q0, const double* qd0) {
  mj_resetData(m_, d_);
  for (int i = 0; i < p_.n; ++i) {
    d_->qpos[i] = q0[i];
    d_->qvel[i] = qd0[i];
  }
  mj_forward(m_, d_);
}

void MujocoArm::passive(const mjModel* m, mjData* d) {
  const sim::PlantParams& p = *g_friction;
  for (int i = 0; i < m->nv; ++i) {
    const sim::JointPlantParams& j = p.joints[i];
    d->qfrc_passive[i] -= j.gear_ratio * sim::Plant::friction(j.friction, d->qvel[i], d->qpos[i]);
  }
}

void MujocoArm::advance(const double* tau, double h) {
  for (int i = 0; i < p_.n; ++i) d_->ctrl[i] = p_.joints[i].gear_ratio * tau[i];
  const long steps = std::lround(h / m_->opt.timestep);
  g_friction = &p_;
  mjcb_passive = &MujocoArm::passive;
  for (long k = 0; k < steps; ++k) mj_step(m_, d_);
  mjcb_passive = nullptr;
  g_friction = nullptr;
}

const double* MujocoArm::q() const { return d_->qpos; }
const double* MujocoArm::qd() const { return d_->qvel; }

}  // namespace mrm::mujoco_peer
