// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: YAML text through the bench loader (bench_config/). A
// bench is three files (bench -> conditions, situations); the first input
// byte picks which one gets the fuzzed text, the other two are the shipped
// config/ files, so every reader is reached. Asserts the loader's contract:
// false with an error naming a file, or true; never a crash or an exception.
// The family-margin check (loop analysis over the module family, ~ms per
// load) is off: it reads no text.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "bench_config/bench_loader.h"
#include "tests/support/temp_dir.h"

namespace {

std::string g_dir;
std::string g_shipped[3];
const char* const kNames[3] = {"bench.yaml", "conditions.yaml", "situations.yaml"};

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Put(const std::string& path, const char* data, size_t n) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data, 1, n, f) != n || std::fclose(f) != 0) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::string tmpl = mrm::test::TempDir() + "/mrm_fuzz_config.XXXXXX";
  if (!mkdtemp(tmpl.data())) std::abort();
  g_dir = tmpl;
  // The shipped bench, with the file names the fuzzed bench text would use.
  std::string bench = Slurp(MRM_SOURCE_DIR "/config/bench_2joint.yaml");
  g_shipped[0] = bench;
  g_shipped[1] = Slurp(MRM_SOURCE_DIR "/config/conditions.yaml");
  g_shipped[2] = Slurp(MRM_SOURCE_DIR "/config/situations.yaml");
  for (const std::string& s : g_shipped) {
    if (s.empty()) std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 3;
  for (int i = 0; i < 3; ++i) {
    const std::string path = g_dir + "/" + kNames[i];
    if (i == which)
      Put(path, reinterpret_cast<const char*>(data + 1), size - 1);
    else
      Put(path, g_shipped[i].data(), g_shipped[i].size());
  }
  mrm::sim::BenchConfig bench;
  std::string error;
  mrm::config::LoadOptions options;
  options.family_margins = false;
  const bool ok = mrm::config::load_bench(g_dir + "/bench.yaml", &bench, &error, options);
  if (!ok && error.find(".yaml") == std::string::npos) std::abort();
  return 0;
}
