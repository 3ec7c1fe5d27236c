// SPDX-License-Identifier: Apache-2.0
// The checks of a path given on the command line, made before the program
// does any work: "" when the path will do, else the reason it will not. A
// program that builds a path from several flags (a folder and a name) checks
// the result with the same functions.
#pragma once

#include <string>

namespace mrm::cli {

// A file to create or replace: not a folder, its folder exists and is
// writable, and an existing file is writable.
std::string output_file_problem(const std::string& path);

// A folder to write into: an existing writable folder, or one that can be
// made (the nearest existing parent is a writable folder).
std::string output_folder_problem(const std::string& path);

// A file to read: exists, is a regular file (or a FIFO / character device),
// and is readable.
std::string input_file_problem(const std::string& path);

// Writes `text` to path.tmp, then renames it over `path`: a reader never sees
// half a file, and a failed write leaves the earlier file as it was.
bool write_atomically(const std::string& path, const std::string& text, std::string* error);

}  // namespace mrm::cli
