// SPDX-License-Identifier: Apache-2.0
#include "bench_config/margin_cache.h"

#include <openssl/evp.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace mrm::config {

namespace {

static_assert(std::is_trivially_copyable_v<analysis::WorstCase>,
              "WorstCase is stored as its bytes");
static_assert(std::is_trivially_copyable_v<analysis::LoopPoint>, "LoopPoint is hashed as bytes");

struct Entry {
  control::JointControlParams p;
  analysis::FamilyRange r;
  analysis::LawVariant law;
  analysis::WorstCase wc;
};

std::mutex g_mutex;
std::vector<Entry> g_memory;
MarginCacheStats g_stats;

std::filesystem::path cache_dir() {
  if (const char* d = std::getenv("MRM_MARGIN_CACHE_DIR"); d && *d) {
    if (std::strcmp(d, "off") == 0) return {};
    return d;
  }
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) {
    return std::filesystem::path(x) / "mrm-adrc" / "margins";
  }
  if (const char* h = std::getenv("HOME"); h && *h) {
    return std::filesystem::path(h) / ".cache" / "mrm-adrc" / "margins";
  }
  return {};
}

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new()) { EVP_DigestInit_ex(ctx_, EVP_sha256(), nullptr); }
  ~Sha256() { EVP_MD_CTX_free(ctx_); }
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void add(const void* data, size_t size) { EVP_DigestUpdate(ctx_, data, size); }
  template <typename T>
  void add_value(const T& v) {
    add(&v, sizeof v);
  }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx_, md, &len);
    return to_hex(md, len);
  }
  static std::string to_hex(const unsigned char* b, size_t n) {
    static const char* kDigits = "0123456789abcdef";
    std::string s;
    for (size_t i = 0; i < n; ++i) {
      s += kDigits[b[i] >> 4];
      s += kDigits[b[i] & 15];
    }
    return s;
  }

 private:
  EVP_MD_CTX* ctx_;
};

constexpr const char* kMagic = "mrm-margin-cache";

bool read_file(const std::filesystem::path& f, analysis::WorstCase* wc) {
  std::ifstream in(f);
  std::string magic, hex;
  int version = 0;
  size_t size = 0;
  if (!(in >> magic >> version >> size >> hex)) return false;
  if (magic != kMagic || version != kMarginCacheVersion || size != sizeof *wc ||
      hex.size() != 2 * size) {
    return false;
  }
  unsigned char bytes[sizeof *wc];
  for (size_t i = 0; i < size; ++i) {
    unsigned v = 0;
    if (std::sscanf(hex.c_str() + 2 * i, "%2x", &v) != 1) return false;
    bytes[i] = static_cast<unsigned char>(v);
  }
  std::memcpy(wc, bytes, sizeof *wc);
  return true;
}

void write_file(const std::filesystem::path& dir, const std::string& key,
                const analysis::WorstCase& wc) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return;  // the cache is an optimisation: no folder, no file
  std::ostringstream tmp_name;
  tmp_name << key << ".tmp." << getpid() << "." << std::this_thread::get_id();
  const std::filesystem::path tmp = dir / tmp_name.str();
  {
    std::ofstream out(tmp);
    out << kMagic << " " << kMarginCacheVersion << " " << sizeof wc << " "
        << Sha256::to_hex(reinterpret_cast<const unsigned char*>(&wc), sizeof wc) << "\n";
    if (!out) {
      std::filesystem::remove(tmp, ec);
      return;
    }
  }
  std::filesystem::rename(tmp, dir / key, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

// Equal gains, compared through their table: a memcmp of the struct would
// read its padding bytes, which differ between equal copies.
bool same_params(const control::JointControlParams& a, const control::JointControlParams& b) {
  size_t count = 0;
  const control::ParamInfo<control::JointControlParams>* table =
      control::joint_control_param_table(&count);
  for (size_t i = 0; i < count; ++i) {
    const double x = table[i].get(a), y = table[i].get(b);
    if (std::memcmp(&x, &y, sizeof x) != 0) return false;
  }
  return true;
}

}  // namespace

std::string margin_cache_key(const control::JointControlParams& p, const analysis::FamilyRange& r,
                             analysis::LawVariant law) {
  Sha256 h;
  h.add(kMagic, std::strlen(kMagic));
  h.add_value(kMarginCacheVersion);
  h.add_value(sizeof(analysis::WorstCase));
  h.add_value(sizeof(analysis::LoopPoint));
  h.add_value(analysis::kLoopStates);
  // Every gain by its table (no padding bytes), the range, the law.
  size_t count = 0;
  const control::ParamInfo<control::JointControlParams>* table =
      control::joint_control_param_table(&count);
  for (size_t i = 0; i < count; ++i) {
    h.add(table[i].name, std::strlen(table[i].name) + 1);
    h.add_value(table[i].get(p));
  }
  h.add_value(r);
  h.add_value(static_cast<int>(law));
  // The code: the whole grid, and the loop's matrix at a probe point every
  // kProbeStride of it (every velocity, inertia ratio band and slope choice
  // gets some), so that a change of the loop model changes the key.
  const std::vector<analysis::LoopPoint> grid = analysis::family_grid(p, r);
  h.add_value(grid.size());
  for (const analysis::LoopPoint& at : grid) h.add_value(at);
  constexpr size_t kProbeStride = 97;
  for (size_t i = 0; i < grid.size(); i += kProbeStride) {
    const analysis::LoopMatrix a = analysis::loop_matrix(p, grid[i], law);
    h.add(a.data(), sizeof(double) * static_cast<size_t>(a.size()));
  }
  return h.hex();
}

analysis::WorstCase cached_worst_case(const control::JointControlParams& p,
                                      const analysis::FamilyRange& r, analysis::LawVariant law) {
  {
    const std::lock_guard<std::mutex> lock(g_mutex);
    for (const Entry& e : g_memory) {
      if (same_params(e.p, p) && std::memcmp(&e.r, &r, sizeof r) == 0 && e.law == law) {
        ++g_stats.memory_hits;
        return e.wc;
      }
    }
  }
  // Outside the lock: two threads may compute the same set once each (same result).
  const std::filesystem::path dir = cache_dir();
  const std::string key = dir.empty() ? "" : margin_cache_key(p, r, law);
  analysis::WorstCase wc;
  bool from_disk = !dir.empty() && read_file(dir / key, &wc);
  if (!from_disk) {
    wc = analysis::worst_case(p, r, law);
    if (!dir.empty()) write_file(dir, key, wc);
  }
  const std::lock_guard<std::mutex> lock(g_mutex);
  ++(from_disk ? g_stats.disk_hits : g_stats.computed);
  g_memory.push_back({p, r, law, wc});
  return wc;
}

MarginCacheStats margin_cache_stats() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_stats;
}

void clear_margin_cache_memory() {
  const std::lock_guard<std::mutex> lock(g_mutex);
  g_memory.clear();
  g_stats = {};
}

}  // namespace mrm::config
