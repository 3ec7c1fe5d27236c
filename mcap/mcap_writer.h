// SPDX-License-Identifier: Apache-2.0
// Writes an MCAP file (https://mcap.dev/spec, version 0): the magic, a Header,
// the messages in uncompressed Chunks, each followed by its Message Index
// records, then Data End with the data section's CRC32, a Summary section
// (every Schema and Channel again, Statistics, Chunk Indexes, Metadata
// Indexes), Summary Offsets and the Footer with the summary's CRC32. Schemas
// and channels are written into the chunk that first needs them, so a chunk
// can be read alone. The file goes to PATH.tmp and is renamed to PATH by
// close(): a reader never sees half a file.
//
// Not for the real-time path: it allocates and does file I/O.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mrm::mcap {

using KeyValues = std::vector<std::pair<std::string, std::string>>;  // written sorted by key

struct WriterOptions {
  std::string profile;               // Header.profile ("" for none)
  std::string library = "mrm-adrc";  // Header.library
  uint64_t chunk_size = 1u << 20;    // a chunk is closed once its records reach this
};

class Writer {
 public:
  Writer() = default;
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  ~Writer();  // an unclosed file is removed

  // Creates PATH.tmp and writes the magic and Header.
  bool open(const std::string& path, const WriterOptions& opt, std::string* error);
  // Ids from 1, in call order.
  uint16_t add_schema(const std::string& name, const std::string& encoding,
                      const std::string& data);
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding, const KeyValues& metadata = {});
  // The channel's sequence number counts up from 0.
  void add_message(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                   const void* data, size_t size);
  void add_metadata(const std::string& name, const KeyValues& values);
  // Flushes the last chunk, writes the summary and footer, renames into place.
  bool close(std::string* error);

  uint64_t message_count() const { return message_count_; }

 private:
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    uint16_t schema_id;
    std::string topic, encoding;
    KeyValues metadata;
    uint32_t sequence = 0;
  };
  struct ChunkIndex {
    uint64_t start_time, end_time, offset, length, index_length, size;
    std::map<uint16_t, uint64_t> index_offsets;
  };
  void need_in_chunk(uint16_t channel_id);
  void flush_chunk();
  void put(const std::string& bytes);  // to the file, through the CRC

  std::FILE* f_ = nullptr;
  std::string path_, tmp_;
  WriterOptions opt_;
  bool failed_ = false;
  uint64_t offset_ = 0;  // bytes written
  uint32_t crc_ = 0;     // of the bytes written since the last reset

  std::vector<Schema> schemas_;    // id = index + 1
  std::vector<Channel> channels_;  // id = index + 1
  std::vector<std::pair<std::string, KeyValues>> metadata_;
  std::vector<std::pair<uint64_t, uint64_t>> metadata_at_;  // offset, length

  // The open chunk: its records, time span, per-channel (log time, offset).
  std::string chunk_;
  uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_message_ = false;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_index_;
  std::vector<bool> schema_in_chunk_, channel_in_chunk_;
  std::vector<ChunkIndex> chunks_;

  uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
  std::map<uint16_t, uint64_t> per_channel_;
};

}  // namespace mrm::mcap
