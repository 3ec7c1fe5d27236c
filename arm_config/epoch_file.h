// SPDX-License-Identifier: Apache-2.0
// The boot epoch of an authenticated bus kept across reboots (firmware/auth:
// the freshness value is (epoch, SYNC counter)). The master keeps its boot
// count: read, +1, written before its first SYNC, so no two boots share an
// epoch and an earlier boot's recorded frames are stale in the next. A
// joint keeps the highest epoch it took and boots refusing anything below.
//
// Format: one decimal number and a newline. Written atomically (a temporary
// file, fsync, rename, fsync of the folder): a power cut leaves the old
// value or the new, never a torn one. Default path: the key file's + ".epoch".
#pragma once

#include <cstdint>
#include <string>

namespace mrm::arm {

// The state file beside a key file.
std::string epoch_file_for(const std::string& key_file);

enum class EpochRead { kOk, kMissing, kBad };
// kOk and *value; kMissing (no such file); kBad and *error naming the file
// and what is wrong (not a number, out of range, unreadable).
EpochRead read_epoch(const std::string& path, uint32_t* value, std::string* error);

// Writes `value` atomically and durably; false and *error otherwise.
bool write_epoch(const std::string& path, uint32_t value, std::string* error);

// The master's boot: the kept count + 1 (1 when the file is missing, with
// *note saying so), written durably before it is returned. False and *error
// for a corrupt file, an exhausted count or a failed write.
bool next_boot_epoch(const std::string& path, uint32_t* epoch, std::string* note,
                     std::string* error);

}  // namespace mrm::arm
