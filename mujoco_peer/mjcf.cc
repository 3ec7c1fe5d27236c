// SPDX-License-Identifier: Apache-2.0
// MJCF from the plant's parameters (mjcf.h), compiled through MuJoCo's
// in-memory file system.
#include "mujoco_peer/mjcf.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

#include "sim_bus/shortest_double.h"

namespace mrm::mujoco_peer {

namespace {

// The shortest text that reads back as the same double.
std::string num(double v) {
  char buf[32];
  return std::string(buf, sim::write_shortest(buf, v));
}

// The plant's rod has no inertia about its own axis; MuJoCo refuses a moving
// body with an inertia below mjMINVAL (1e-15), so the rod gets this much. It
// shows only when the axes turn: 1.4e-13 of the largest mass entry on the
// reference test's spatial arms (link inertias >= 1e-4 kg m^2), where the
// planar ones agree to 1e-15.
constexpr double kRodAxialInertia = 1e-14;

}  // namespace

std::string arm_mjcf(const sim::PlantParams& p, const MjcfOptions& options) {
  std::ostringstream s;
  s << "<mujoco model=\"arm\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option timestep=\"" << num(options.timestep_s) << "\" integrator=\""
    << options.integrator << "\" gravity=\"0 " << num(-p.gravity_m_s2) << " 0\">\n"
    << "    <flag contact=\"disable\" constraint=\"disable\"/>\n"
    << "  </option>\n"
    << "  <worldbody>\n";
  std::string indent = "    ";
  for (int i = 0; i < p.n; ++i) {
    const sim::JointPlantParams& j = p.joints[i];
    std::string pos = "0 0 0", quat = "1 0 0 0";
    if (i > 0) {
      const sim::JointPlantParams& prev = p.joints[i - 1];
      pos = num(prev.link_length_m) + " 0 0";
      // -90 degrees about x: z_i = y_{i-1} (plant_params.h, JointAxis).
      if (j.axis == sim::JointAxis::kPerpendicular) {
        quat = num(std::sqrt(0.5)) + " " + num(-std::sqrt(0.5)) + " 0 0";
      }
    }
    const double armature =
        options.armature ? j.rotor_inertia_kgm2 * j.gear_ratio * j.gear_ratio : 0.0;
    s << indent << "<body name=\"link" << i + 1 << "\" pos=\"" << pos << "\" quat=\"" << quat
      << "\">\n"
      << indent << "  <joint name=\"q" << i + 1 << "\" type=\"hinge\" axis=\"0 0 1\" armature=\""
      << num(armature) << "\" damping=\"0\"/>\n"
      << indent << "  <inertial pos=\"" << num(j.link_com_m) << " 0 0\" mass=\""
      << num(j.link_mass_kg) << "\" diaginertia=\"" << num(kRodAxialInertia) << " "
      << num(j.link_inertia_kgm2) << " " << num(j.link_inertia_kgm2) << "\"/>\n";
    indent += "  ";
  }
  for (int i = p.n; i > 0; --i) {
    indent.resize(indent.size() - 2);
    s << indent << "</body>\n";
  }
  s << "  </worldbody>\n";
  s << "  <actuator>\n";
  for (int i = 0; i < p.n; ++i) {
    s << "    <motor joint=\"q" << i + 1 << "\" gear=\"1\"/>\n";
  }
  s << "  </actuator>\n</mujoco>\n";
  return s.str();
}

mjModel* load_arm_model(const sim::PlantParams& p, const MjcfOptions& options, std::string* error) {
  const std::string xml = arm_mjcf(p, options);
  // 2 MB (every file's name inline): one a thread, kept, rather than a fresh
  // mapping for every model the reference tests load (hundreds).
  static thread_local const std::unique_ptr<mjVFS> vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "arm.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    *error = "MuJoCo's file system refused the model";
    return nullptr;
  }
  const int k = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[k], xml.data(), xml.size());
  char buf[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), buf, sizeof buf);
  mj_deleteVFS(vfs.get());
  if (!m) *error = std::string("MuJoCo refused the arm's MJCF: ") + buf;
  return m;
}

}  // namespace mrm::mujoco_peer
