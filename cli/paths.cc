// SPDX-License-Identifier: Apache-2.0
#include "cli/paths.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace mrm::cli {

namespace fs = std::filesystem;

namespace {

// The folder a new file of `path` would go into ("." for a bare name).
fs::path folder_of(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

std::string writable_folder_problem(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) return ": the folder " + dir.string() + " does not exist";
  if (!fs::is_directory(st)) return ": " + dir.string() + " is not a folder";
  if (access(dir.c_str(), W_OK | X_OK) != 0) {
    return ": the folder " + dir.string() + " is not writable";
  }
  return "";
}

}  // namespace

std::string output_file_problem(const std::string& path) {
  if (path.empty()) return "is empty: a file name is needed";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) return "is a folder, not a file";
  if (fs::exists(st)) {
    if (access(path.c_str(), W_OK) != 0) return "exists and is not writable";
  }
  const std::string p = writable_folder_problem(folder_of(path));
  return p.empty() ? p : "cannot be written" + p;
}

std::string output_folder_problem(const std::string& path) {
  if (path.empty()) return "is empty: a folder name is needed";
  std::error_code ec;
  fs::path dir = path;
  if (fs::exists(fs::status(dir, ec))) {
    if (!fs::is_directory(fs::status(dir, ec))) return "is a file, not a folder";
    if (access(dir.c_str(), W_OK | X_OK) != 0) return "is not a writable folder";
    return "";
  }
  // A folder to make: its nearest existing ancestor must take it.
  while (!dir.empty() && !fs::exists(fs::status(dir, ec))) dir = dir.parent_path();
  if (dir.empty()) dir = ".";
  const std::string p = writable_folder_problem(dir);
  return p.empty() ? p : "cannot be made" + p;
}

std::string input_file_problem(const std::string& path) {
  if (path.empty()) return "is empty: a file name is needed";
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) return "does not exist";
  if (fs::is_directory(st)) return "is a folder, not a file";
  if (access(path.c_str(), R_OK) != 0) return "is not readable";
  return "";
}

bool write_atomically(const std::string& path, const std::string& text, std::string* error) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    f.close();
    if (f.good() && std::rename(tmp.c_str(), path.c_str()) == 0) return true;
  }
  std::remove(tmp.c_str());
  if (error) *error = "cannot write " + path;
  return false;
}

}  // namespace mrm::cli
