// SPDX-License-Identifier: Apache-2.0
#include "arm_config/config_search.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <vector>

namespace mrm::config {

namespace {

namespace fs = std::filesystem;

constexpr const char* kSystemConfig = "/etc/mrm/bench_2joint.yaml";

// <folder of the running executable>/../REL ("" when /proc is unreadable).
std::string beside_executable(const char* rel) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  return (exe.parent_path().parent_path() / rel).string();
}

std::string build_tree_config() { return beside_executable("config/bench_2joint.yaml"); }

bool is_file(const std::string& p) {
  std::error_code ec;
  return !p.empty() && fs::is_regular_file(p, ec);
}

}  // namespace

std::string default_bench_config() {
  const char* env = std::getenv("MRM_CONFIG");
  // A set MRM_CONFIG is the user's choice: taken even when missing, so the
  // loader names it instead of silently falling back.
  if (env && *env) return env;
  for (const std::string& p : {std::string(kSystemConfig), build_tree_config()}) {
    if (is_file(p)) return p;
  }
  return "";
}

std::string bench_config_search_text() {
  return std::string("no bench file: --config not given, MRM_CONFIG unset, no ") + kSystemConfig +
         ", no " + build_tree_config() + " (give --config FILE or set MRM_CONFIG)";
}

std::string default_dbc() {
  const char* env = std::getenv("MRM_DBC");
  if (env && *env) return env;
  for (const std::string& p :
       {beside_executable("share/mrm/mrm.dbc"), beside_executable("config/mrm.dbc")}) {
    if (is_file(p)) return p;
  }
  return "";
}

}  // namespace mrm::config
