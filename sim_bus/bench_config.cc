#include "sim_bus/bench_config.h"

namespace mrm::sim {

control::SineTrajectory joint_trajectory(const BenchConfig& bench, const Situation& sit, int i) {
  const JointBench& jb = bench.joints[i];
  const auto& terms = sit.trajectories[jb.trajectory_of_joint - 1];
  control::SineTrajectory t;
  t.set(terms.data(), static_cast<int>(terms.size()), jb.trajectory_scale);
  return t;
}

}  // namespace mrm::sim
