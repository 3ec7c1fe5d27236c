// SPDX-License-Identifier: Apache-2.0
#include "sim_bus/bench_auth.h"

namespace mrm::sim {

bool enable_bench_auth(const arm::ArmConfig& bench, SimEndpoint* endpoint, std::string* error) {
  const arm::KeyRecord& rec = bench.bus.keys;
  uint8_t keys[kMaxJoints][auth::kKeyBytes] = {};
  for (int j = 0; j <= bench.n(); ++j) {
    if (!rec.count(j)) {
      *error = "key file " + bench.bus.key_file + ": the master's record has no key for node " +
               std::to_string(j);
      return false;
    }
  }
  for (int i = 0; i < bench.n(); ++i) {
    for (size_t b = 0; b < auth::kKeyBytes; ++b) keys[i][b] = rec.at(i + 1)[b];
  }
  if (!endpoint->enable_auth(keys, rec.at(0).data(), bench.bus.epoch)) {
    *error = "key file " + bench.bus.key_file + ": mbedTLS refused a key";
    return false;
  }
  return true;
}

}  // namespace mrm::sim
