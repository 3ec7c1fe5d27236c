// SPDX-License-Identifier: Apache-2.0
#include "mcap/mcap_writer.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace mrm::mcap {

namespace {

constexpr char kMagic[] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum Op : uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian fields of a record's content, as the spec lays them out.
struct Out {
  std::string b;
  Out& u8(uint8_t v) {
    b.push_back(static_cast<char>(v));
    return *this;
  }
  Out& u16(uint16_t v) { return le(v, 2); }
  Out& u32(uint32_t v) { return le(v, 4); }
  Out& u64(uint64_t v) { return le(v, 8); }
  Out& str(const std::string& s) {  // uint32 length, then the bytes
    u32(static_cast<uint32_t>(s.size()));
    b += s;
    return *this;
  }
  Out& map(const KeyValues& kv) {  // uint32 byte length, then sorted pairs
    KeyValues sorted = kv;
    std::sort(sorted.begin(), sorted.end());
    Out inner;
    for (const auto& [k, v] : sorted) inner.str(k).str(v);
    return str(inner.b);
  }
  Out& le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
};

std::string record(uint8_t op, const std::string& content) {
  Out o;
  o.u8(op).u64(content.size());
  o.b += content;
  return o.b;
}

uint32_t crc_of(uint32_t crc, const void* p, size_t n) {
  return static_cast<uint32_t>(
      crc32(crc, static_cast<const Bytef*>(p), static_cast<uInt>(n)));  // n < chunk_size + frame
}

}  // namespace

Writer::~Writer() {
  if (f_) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

void Writer::put(const std::string& bytes) {
  if (!f_ || failed_) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) failed_ = true;
  crc_ = crc_of(crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

bool Writer::open(const std::string& path, const WriterOptions& opt, std::string* error) {
  path_ = path;
  tmp_ = path + ".tmp";
  opt_ = opt;
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    *error = tmp_ + ": " + std::strerror(errno);
    return false;
  }
  crc_ = crc_of(0, nullptr, 0);
  put(std::string(kMagic, sizeof kMagic));
  Out h;
  h.str(opt.profile).str(opt.library);
  put(record(kHeader, h.b));
  return !failed_;
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding,
                            const std::string& data) {
  schemas_.push_back({name, encoding, data});
  schema_in_chunk_.push_back(false);
  return static_cast<uint16_t>(schemas_.size());
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic,
                             const std::string& message_encoding, const KeyValues& metadata) {
  channels_.push_back({schema_id, topic, message_encoding, metadata});
  channel_in_chunk_.push_back(false);
  return static_cast<uint16_t>(channels_.size());
}

namespace {
std::string schema_record(uint16_t id, const std::string& name, const std::string& encoding,
                          const std::string& data) {
  Out o;
  o.u16(id).str(name).str(encoding).str(data);
  return record(kSchema, o.b);
}
std::string channel_record(uint16_t id, uint16_t schema_id, const std::string& topic,
                           const std::string& encoding, const KeyValues& md) {
  Out o;
  o.u16(id).u16(schema_id).str(topic).str(encoding).map(md);
  return record(kChannel, o.b);
}
}  // namespace

// A chunk carries the Schema and Channel records of its messages, so that a
// reader of one chunk alone can decode it.
void Writer::need_in_chunk(uint16_t channel_id) {
  const Channel& c = channels_[channel_id - 1];
  if (c.schema_id != 0 && !schema_in_chunk_[c.schema_id - 1]) {
    const Schema& s = schemas_[c.schema_id - 1];
    chunk_ += schema_record(c.schema_id, s.name, s.encoding, s.data);
    schema_in_chunk_[c.schema_id - 1] = true;
  }
  if (!channel_in_chunk_[channel_id - 1]) {
    chunk_ += channel_record(channel_id, c.schema_id, c.topic, c.encoding, c.metadata);
    channel_in_chunk_[channel_id - 1] = true;
  }
}

void Writer::add_message(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                         const void* data, size_t size) {
  need_in_chunk(channel_id);
  Channel& c = channels_[channel_id - 1];
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Out o;
  o.u8(kMessage).u64(2 + 4 + 8 + 8 + size);
  o.u16(channel_id).u32(c.sequence++).u64(log_time_ns).u64(publish_time_ns);
  chunk_ += o.b;
  chunk_.append(static_cast<const char*>(data), size);
  if (!chunk_has_message_ || log_time_ns < chunk_start_) chunk_start_ = log_time_ns;
  if (!chunk_has_message_ || log_time_ns > chunk_end_) chunk_end_ = log_time_ns;
  chunk_has_message_ = true;
  if (message_count_ == 0 || log_time_ns < start_time_) start_time_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_time_) end_time_ = log_time_ns;
  ++message_count_;
  ++per_channel_[channel_id];
  if (chunk_.size() >= opt_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.start_time = chunk_start_;
  ci.end_time = chunk_end_;
  ci.offset = offset_;
  ci.size = chunk_.size();
  Out c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size());
  c.u32(crc_of(crc_of(0, nullptr, 0), chunk_.data(), chunk_.size())).str("");
  c.u64(chunk_.size());
  c.b += chunk_;
  put(record(kChunk, c.b));
  ci.length = offset_ - ci.offset;
  const uint64_t index_start = offset_;
  for (auto& [channel, entries] : chunk_index_) {  // std::map: channel id order
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    Out e;
    for (const auto& [t, off] : entries) e.u64(t).u64(off);
    Out m;
    m.u16(channel).str(e.b);
    ci.index_offsets[channel] = offset_;
    put(record(kMessageIndex, m.b));
  }
  ci.index_length = offset_ - index_start;
  chunks_.push_back(ci);
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_message_ = false;
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  std::fill(channel_in_chunk_.begin(), channel_in_chunk_.end(), false);
}

void Writer::add_metadata(const std::string& name, const KeyValues& values) {
  metadata_.emplace_back(name, values);
}

bool Writer::close(std::string* error) {
  if (!f_) {
    *error = "not open";
    return false;
  }
  flush_chunk();
  for (const auto& [name, values] : metadata_) {
    Out m;
    m.str(name).map(values);
    const uint64_t at = offset_;
    put(record(kMetadata, m.b));
    metadata_at_.emplace_back(at, offset_ - at);
  }
  Out de;
  de.u32(crc_);
  put(record(kDataEnd, de.b));  // the CRC of every byte before this record

  // The summary: one group per record kind, each located by a Summary Offset.
  crc_ = crc_of(0, nullptr, 0);
  const uint64_t summary_start = offset_;
  std::vector<std::pair<uint8_t, std::pair<uint64_t, uint64_t>>> groups;
  auto group = [&](uint8_t op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t at = offset_;
    for (const std::string& r : records) put(r);
    groups.push_back({op, {at, offset_ - at}});
  };
  std::vector<std::string> rs;
  for (size_t i = 0; i < schemas_.size(); ++i) {
    const Schema& s = schemas_[i];
    rs.push_back(schema_record(static_cast<uint16_t>(i + 1), s.name, s.encoding, s.data));
  }
  group(kSchema, rs);
  rs.clear();
  for (size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = channels_[i];
    rs.push_back(
        channel_record(static_cast<uint16_t>(i + 1), c.schema_id, c.topic, c.encoding, c.metadata));
  }
  group(kChannel, rs);
  rs.clear();
  Out st;
  st.u64(message_count_).u16(static_cast<uint16_t>(schemas_.size()));
  st.u32(static_cast<uint32_t>(channels_.size())).u32(0);
  st.u32(static_cast<uint32_t>(metadata_.size())).u32(static_cast<uint32_t>(chunks_.size()));
  st.u64(start_time_).u64(end_time_);
  Out counts;
  for (const auto& [channel, n] : per_channel_) counts.u16(channel).u64(n);
  st.str(counts.b);
  group(kStatistics, {record(kStatistics, st.b)});
  for (const ChunkIndex& ci : chunks_) {
    Out o, offsets;
    for (const auto& [channel, at] : ci.index_offsets) offsets.u16(channel).u64(at);
    o.u64(ci.start_time).u64(ci.end_time).u64(ci.offset).u64(ci.length).str(offsets.b);
    o.u64(ci.index_length).str("").u64(ci.size).u64(ci.size);
    rs.push_back(record(kChunkIndex, o.b));
  }
  group(kChunkIndex, rs);
  rs.clear();
  for (size_t i = 0; i < metadata_.size(); ++i) {
    Out o;
    o.u64(metadata_at_[i].first).u64(metadata_at_[i].second).str(metadata_[i].first);
    rs.push_back(record(kMetadataIndex, o.b));
  }
  group(kMetadataIndex, rs);
  const uint64_t offsets_start = offset_;
  for (const auto& [op, span] : groups) {
    Out o;
    o.u8(op).u64(span.first).u64(span.second);
    put(record(kSummaryOffset, o.b));
  }
  // The footer's CRC covers the summary up to and including its own offsets.
  Out ft;
  ft.u8(kFooter).u64(8 + 8 + 4).u64(summary_start).u64(offsets_start);
  put(ft.b);
  Out tail;
  tail.u32(crc_);
  tail.b.append(kMagic, sizeof kMagic);
  put(tail.b);

  const bool write_ok = !failed_ && std::fflush(f_) == 0;
  const bool close_ok = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!write_ok || !close_ok) {
    *error = tmp_ + ": write failed: " + std::strerror(errno);
    std::remove(tmp_.c_str());
    return false;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    *error = tmp_ + " -> " + path_ + ": " + std::strerror(errno);
    std::remove(tmp_.c_str());
    return false;
  }
  return true;
}

}  // namespace mrm::mcap
