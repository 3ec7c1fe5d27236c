// SPDX-License-Identifier: Apache-2.0
// Where the programs find their bench file when --config is not given. The
// search order (documented in docs/install.md and in each --help):
//   1. --config FILE (the caller never asks us then),
//   2. $MRM_CONFIG: a bench file,
//   3. /etc/mrm/bench_2joint.yaml: the Debian package's conffile,
//   4. the build tree: <folder of the executable>/../config/bench_2joint.yaml
//      (build/mrm-joint in a source checkout).
// Nothing of the build machine is compiled in: an installed program never
// reads the source folder it was built from.
#pragma once

#include <string>

namespace mrm::config {

// The first candidate that exists, or "" when none does (load_bench then
// says where it looked).
std::string default_bench_config();

// "--config not given; looked at $MRM_CONFIG (unset), /etc/mrm/..., ...":
// the message for a search that found nothing.
std::string bench_config_search_text();

// The DBC (config/mrm.dbc) for mrm-trace decode: $MRM_DBC, then the
// installed <exe>/../share/mrm/mrm.dbc, then the build tree's config/mrm.dbc;
// "" when none exists.
std::string default_dbc();

}  // namespace mrm::config
