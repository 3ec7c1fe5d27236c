// SPDX-License-Identifier: Apache-2.0
#include "arm_config/epoch_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace mrm::arm {
namespace {

bool fail(std::string* error, const std::string& path, const std::string& what) {
  *error = "epoch file " + path + ": " + what;
  return false;
}

bool sync_fd(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return ::close(fd) == 0 && ok;
}

}  // namespace

std::string epoch_file_for(const std::string& key_file) { return key_file + ".epoch"; }

EpochRead read_epoch(const std::string& path, uint32_t* value, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return EpochRead::kMissing;
  std::ifstream in(path);
  if (!in) {
    fail(error, path, "cannot be read");
    return EpochRead::kBad;
  }
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const bool digits = !text.empty() && text.size() <= 10 &&
                      text.find_first_not_of("0123456789") == std::string::npos;
  const unsigned long long v = digits ? std::stoull(text) : 0;
  if (!digits || v > std::numeric_limits<uint32_t>::max()) {
    fail(error, path,
         "'" + text.substr(0, 24) +
             "' is not a boot count (one whole number 0..4294967295); refusing to guess one, "
             "since a lower epoch would let an earlier boot's frames be replayed");
    return EpochRead::kBad;
  }
  *value = static_cast<uint32_t>(v);
  return EpochRead::kOk;
}

bool write_epoch(const std::string& path, uint32_t value, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << value << "\n";
    out.close();
    if (!out) return fail(error, path, "cannot write " + tmp);
  }
  if (!sync_fd(tmp, O_RDONLY)) {
    std::remove(tmp.c_str());
    return fail(error, path, "fsync of " + tmp + ": " + std::strerror(errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return fail(error, path, std::string("rename: ") + std::strerror(errno));
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!sync_fd(dir.empty() ? "." : dir.string(), O_RDONLY | O_DIRECTORY))
    return fail(error, path, "fsync of its folder: " + std::string(std::strerror(errno)));
  return true;
}

bool next_boot_epoch(const std::string& path, uint32_t* epoch, std::string* note,
                     std::string* error) {
  uint32_t kept = 0;
  switch (read_epoch(path, &kept, error)) {
    case EpochRead::kBad:
      return false;
    case EpochRead::kMissing:
      *note = "epoch file " + path + ": missing; this is boot 1 (a new file is written)";
      kept = 0;
      break;
    case EpochRead::kOk:
      note->clear();
      break;
  }
  if (kept == std::numeric_limits<uint32_t>::max())
    return fail(error, path, "the boot count is exhausted; provision new keys");
  if (!write_epoch(path, kept + 1, error)) return false;
  *epoch = kept + 1;
  return true;
}

}  // namespace mrm::arm
