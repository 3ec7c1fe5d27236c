// SPDX-License-Identifier: Apache-2.0
#include "arm_config/key_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mrm::arm {
namespace {

bool fail(std::string* error, const std::string& path, const std::string& what) {
  *error = "key file " + path + ": " + what;
  return false;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string octal(unsigned mode) {
  char b[8];
  std::snprintf(b, sizeof b, "%04o", mode & 07777u);
  return b;
}

}  // namespace

bool load_key_file(const std::string& path, KeyRecord* out, std::string* error) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail(error, path, "missing (cannot stat it)");
  if (!S_ISREG(st.st_mode)) return fail(error, path, "not a regular file");
  if (st.st_uid != ::geteuid()) return fail(error, path, "owned by another user");
  if ((st.st_mode & 077) != 0) {
    return fail(error, path,
                "permissions " + octal(st.st_mode) +
                    ": group or others may read it; it must be owner-only (chmod 600)");
  }
  std::ifstream in(path);
  if (!in) return fail(error, path, "cannot be read");
  KeyRecord keys;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const std::string where = "line " + std::to_string(n) + ": ";
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream s(line);
    std::string node_text, hex, extra;
    if (!(s >> node_text)) continue;
    if (!(s >> hex) || (s >> extra)) return fail(error, path, where + "expected `<node> <key>`");
    char* end = nullptr;
    const long node = std::strtol(node_text.c_str(), &end, 10);
    if (*end != '\0' || node < 0 || node > 63)
      return fail(error, path, where + "node '" + node_text + "' is not 0..63");
    if (keys.count(static_cast<int>(node)))
      return fail(error, path, where + "node " + node_text + " has a key already");
    // The key's length and digits are checked without echoing it.
    if (hex.size() != 2 * auth::kKeyBytes) {
      return fail(error, path,
                  where + "the key of node " + node_text + " is " + std::to_string(hex.size()) +
                      " characters, not " + std::to_string(2 * auth::kKeyBytes) +
                      " hex digits (AES-128)");
    }
    Key k{};
    for (size_t i = 0; i < auth::kKeyBytes; ++i) {
      const int hi = hex_digit(hex[2 * i]), lo = hex_digit(hex[2 * i + 1]);
      if (hi < 0 || lo < 0)
        return fail(error, path, where + "the key of node " + node_text + " is not hex digits");
      k[i] = static_cast<uint8_t>(hi * 16 + lo);
    }
    keys[static_cast<int>(node)] = k;
  }
  if (keys.empty()) return fail(error, path, "holds no key");
  *out = std::move(keys);
  return true;
}

bool joint_keys(const KeyRecord& file, const std::string& path, int node, auth::Keys* out,
                std::string* error) {
  const auto master = file.find(0), own = file.find(node);
  if (master == file.end()) return fail(error, path, "has no key for node 0 (the master's)");
  if (own == file.end())
    return fail(error, path, "has no key for node " + std::to_string(node) + " (this joint)");
  for (size_t i = 0; i < auth::kKeyBytes; ++i) {
    out->master[i] = master->second[i];
    out->node[i] = own->second[i];
  }
  return true;
}

bool matches_record(const KeyRecord& joint, const std::string& joint_path, const KeyRecord& record,
                    const std::string& record_path, int node, std::string* error) {
  for (const int n : {0, node}) {
    const auto a = joint.find(n), b = record.find(n);
    if (b == record.end()) {
      return fail(error, record_path,
                  "the master's record has no key for node " + std::to_string(n));
    }
    if (a == joint.end() || a->second != b->second) {
      return fail(error, joint_path,
                  "the key of node " + std::to_string(n) + " differs from the master's record in " +
                      record_path);
    }
  }
  return true;
}

bool write_joint_key_file(const std::string& path, const KeyRecord& record, int node,
                          std::string* error) {
  std::string text;
  for (const int n : {0, node}) {
    const auto k = record.find(n);
    if (k == record.end())
      return fail(error, path, "the master's record has no key for node " + std::to_string(n));
    text += std::to_string(n) + " ";
    for (const uint8_t b : k->second) {
      char h[3];
      std::snprintf(h, sizeof h, "%02x", b);
      text += h;
    }
    text += "\n";
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (fd < 0) return fail(error, path, "cannot be created");
  const bool ok = ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  if (::close(fd) != 0 || !ok) return fail(error, path, "cannot be written");
  return true;
}

}  // namespace mrm::arm
