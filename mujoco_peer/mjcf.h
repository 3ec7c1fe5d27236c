// SPDX-License-Identifier: Apache-2.0
// The plant's arm (sim_bus/plant_params.h) as a MuJoCo model, written as MJCF
// from the parameters, never by hand per arm. Body i is link i in its joint's
// frame (x along the link, z the joint axis, plant_params.h JointAxis): a
// hinge about z at the origin, the centre of mass at (link_com_m, 0, 0), a
// slender rod's inertia diag(~0, I, I) about it (mjcf.cc: MuJoCo's minimum
// about the rod's axis), the next body at
// (link_length_m, 0, 0) turned -90 degrees about x when the next joint is
// kPerpendicular. Gravity -y of the base, no contacts.
//
// The rotors: the paper's eq. (1) gives each rotor i the kinetic energy
// 1/2 Im_i (gamma_i thetad_i + z_i' omega_{i-1})^2. MuJoCo's joint armature
// adds only Im_i gamma_i^2 to the mass matrix's diagonal; the rest of R(q)
// (the off-diagonal Im_i gamma_i z_i' z_j and the Im_i carried by the joints
// before i, with their velocity products) has no counterpart in MuJoCo.
// MjcfOptions::armature says whether the model gets that diagonal part.
#pragma once

#include <string>

#include "sim_bus/plant_params.h"

struct mjModel_;
typedef struct mjModel_ mjModel;

namespace mrm::mujoco_peer {

struct MjcfOptions {
  bool armature = false;           // Im gamma^2 on each joint (the rotor's diagonal part)
  double timestep_s = 1e-3;        // MuJoCo's step
  const char* integrator = "RK4";  // MJCF names: Euler, RK4, implicit
};

// The model as MJCF text.
std::string arm_mjcf(const sim::PlantParams& p, const MjcfOptions& options);

// The model compiled by MuJoCo from arm_mjcf (through its in-memory file
// system); nullptr with *error set when MuJoCo refuses it. Free with mj_deleteModel.
mjModel* load_arm_model(const sim::PlantParams& p, const MjcfOptions& options, std::string* error);

}  // namespace mrm::mujoco_peer
