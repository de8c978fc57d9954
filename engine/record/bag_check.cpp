#include "engine/record/bag_check.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <map>
#include <set>
#include <string_view>
#include <utility>
#include <vector>

#include <bzlib.h>
#include <roslz4/lz4s.h>

#include "engine/common/error.h"

namespace pushtamp::record {

namespace {

constexpr std::string_view kVersionLine = "#ROSBAG V2.0\n";
constexpr std::uint64_t kMaxChunkBytes = 256ull << 20;
enum Op : std::uint8_t { kMessage = 0x02, kBagHeader = 0x03, kIndex = 0x04, kChunk = 0x05, kChunkInfo = 0x06, kConnection = 0x07 };

struct Record {
  std::uint64_t start = 0;           // offset of its header length in the buffer
  std::map<std::string, std::string_view> fields;
  std::uint8_t op = 0;
  std::string_view data;
  std::uint64_t end = 0;             // offset just past it
};

class Checker {
 public:
  // inside: "" for the file itself, else where the bytes are ("the chunk at byte N, uncompressed")
  Checker(std::string_view bytes, const std::string& file, std::string inside = "")
      : b_(bytes), file_(file), inside_(std::move(inside)) {}

  [[noreturn]] void Fail(std::uint64_t at, const std::string& what) const {
    throw FileError(file_, "not a readable ros bag: " + (inside_.empty() ? "" : "in " + inside_ + ", ") + "at byte " +
                               std::to_string(at) + ": " + what);
  }

  std::uint32_t U32(std::string_view s, std::uint64_t at) const {
    std::uint32_t v;
    std::memcpy(&v, s.data() + at, 4);
    return v;
  }

  // name=value fields, each after its 4-byte length, filling s exactly
  std::map<std::string, std::string_view> Fields(std::string_view s, std::uint64_t at) const {
    std::map<std::string, std::string_view> fields;
    std::uint64_t p = 0;
    while (p < s.size()) {
      if (s.size() - p < 4) Fail(at, "a header field's length is cut off");
      const std::uint32_t n = U32(s, p);
      p += 4;
      if (n > s.size() - p) Fail(at, "a header field is longer than its header");
      const std::string_view f = s.substr(p, n);
      const size_t eq = f.find('=');
      if (eq == std::string_view::npos) Fail(at, "a header field has no '='");
      fields[std::string(f.substr(0, eq))] = f.substr(eq + 1);
      p += n;
    }
    return fields;
  }

  Record Read(std::uint64_t at) const {
    Record r;
    r.start = at;
    if (b_.size() - at < 4) Fail(at, "a record's header length is cut off");
    const std::uint32_t header_len = U32(b_, at);
    if (header_len > b_.size() - at - 4) Fail(at, "a record's header is longer than the file");
    r.fields = Fields(b_.substr(at + 4, header_len), at);
    const std::uint64_t data_at = at + 4 + header_len;
    if (b_.size() - data_at < 4) Fail(at, "a record's data length is cut off");
    const std::uint32_t data_len = U32(b_, data_at);
    if (data_len > b_.size() - data_at - 4) Fail(at, "a record's data is longer than the file");
    r.data = b_.substr(data_at + 4, data_len);
    r.end = data_at + 4 + data_len;
    r.op = static_cast<std::uint8_t>(Field(r, "op", 1)[0]);
    return r;
  }

  // a field of exactly `size` bytes (0: any size)
  std::string_view Field(const Record& r, const char* name, size_t size) const {
    const auto it = r.fields.find(name);
    if (it == r.fields.end()) Fail(r.start, std::string("a record lacks its '") + name + "' field");
    if (size && it->second.size() != size) Fail(r.start, std::string("the '") + name + "' field has the wrong size");
    return it->second;
  }
  std::uint32_t Field32(const Record& r, const char* name) const { return U32(Field(r, name, 4), 0); }
  std::uint64_t Field64(const Record& r, const char* name) const {
    std::uint64_t v;
    std::memcpy(&v, Field(r, name, 8).data(), 8);
    return v;
  }

  std::string_view bytes() const { return b_; }

 private:
  std::string_view b_;
  const std::string& file_;
  std::string inside_;
};

// the records inside a chunk (uncompressed): connections and messages; returns their offsets
std::set<std::uint64_t> CheckChunkRecords(std::string_view data, std::uint64_t chunk_at, const std::string& file) {
  const Checker c(data, file, "the chunk at byte " + std::to_string(chunk_at) + " (uncompressed)");
  std::set<std::uint64_t> starts;
  for (std::uint64_t at = 0; at < data.size();) {
    const Record r = c.Read(at);
    if (r.op == kMessage) {
      c.Field32(r, "conn");
      c.Field(r, "time", 8);
    } else if (r.op == kConnection) {
      c.Field32(r, "conn");
      c.Field(r, "topic", 0);
      c.Fields(r.data, at);
    } else {
      c.Fail(at, "a chunk holds a record of op " + std::to_string(r.op));
    }
    starts.insert(at);
    at = r.end;
  }
  return starts;
}

}  // namespace

void CheckBagStructure(const std::string& bytes, const std::string& file) {
  if (bytes.compare(0, kVersionLine.size(), kVersionLine) != 0) {
    throw FileError(file, "not a readable ros bag: it does not start with \"#ROSBAG V2.0\"");
  }
  const Checker c(bytes, file);
  std::set<std::uint64_t> starts, chunks;
  std::uint64_t index_pos = 0;
  // the last chunk: its uncompressed size and where its records start
  bool have_chunk = false;
  std::uint64_t chunk_size = 0;
  std::set<std::uint64_t> chunk_records;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> chunk_infos;  // (record, chunk_pos)
  for (std::uint64_t at = kVersionLine.size(); at < bytes.size();) {
    const Record r = c.Read(at);
    starts.insert(at);
    switch (r.op) {
      case kBagHeader:
        if (at != kVersionLine.size()) c.Fail(at, "a second bag header");
        index_pos = c.Field64(r, "index_pos");
        c.Field32(r, "conn_count");
        c.Field32(r, "chunk_count");
        break;
      case kChunk: {
        const std::string_view compression = c.Field(r, "compression", 0);
        chunk_size = c.Field32(r, "size");
        if (chunk_size > kMaxChunkBytes) c.Fail(at, "a chunk of more than 256 MiB");
        // its records, decompressed as librosbag will (lz4 in roslz4's framing, bz2)
        std::string plain;
        if (compression == "none") {
          if (chunk_size != r.data.size()) c.Fail(at, "an uncompressed chunk whose size is not its length");
          plain = std::string(r.data);
        } else if (compression == "lz4" || compression == "bz2") {
          plain.resize(chunk_size);
          unsigned int out = static_cast<unsigned int>(chunk_size);
          std::string in(r.data);
          const bool ok = compression == "lz4"
                              ? roslz4_buffToBuffDecompress(in.data(), static_cast<unsigned int>(in.size()), plain.data(),
                                                            &out) == ROSLZ4_OK
                              : BZ2_bzBuffToBuffDecompress(plain.data(), &out, in.data(),
                                                           static_cast<unsigned int>(in.size()), 0, 0) == BZ_OK;
          if (!ok || out != chunk_size) c.Fail(at, "a " + std::string(compression) + " chunk that does not decompress to its size");
        } else {
          c.Fail(at, "an unknown chunk compression");
        }
        chunk_records = CheckChunkRecords(plain, at, file);
        have_chunk = true;
        chunks.insert(at);
        break;
      }
      case kIndex: {
        if (!have_chunk) c.Fail(at, "an index before any chunk");
        if (c.Field32(r, "ver") != 1) c.Fail(at, "an index of an unknown version");
        c.Field32(r, "conn");
        const std::uint64_t count = c.Field32(r, "count");
        if (r.data.size() != count * 12) c.Fail(at, "an index whose length is not 12 bytes per entry");
        for (std::uint64_t k = 0; k < count; ++k) {
          const std::uint32_t offset = c.U32(r.data, k * 12 + 8);
          if (offset >= chunk_size || !chunk_records.count(offset)) {
            c.Fail(at, "an index entry that points outside its chunk's records");
          }
        }
        break;
      }
      case kConnection:
        c.Field32(r, "conn");
        c.Field(r, "topic", 0);
        c.Fields(r.data, at);
        break;
      case kChunkInfo: {
        if (c.Field32(r, "ver") != 1) c.Fail(at, "a chunk info of an unknown version");
        chunk_infos.emplace_back(at, c.Field64(r, "chunk_pos"));
        c.Field(r, "start_time", 8);
        c.Field(r, "end_time", 8);
        const std::uint64_t count = c.Field32(r, "count");
        if (r.data.size() != count * 8) c.Fail(at, "a chunk info whose length is not 8 bytes per connection");
        break;
      }
      case kMessage:
        c.Fail(at, "a message outside a chunk");
      default:
        c.Fail(at, "a record of unknown op " + std::to_string(r.op));
    }
    at = r.end;
  }
  if (starts.empty() || *starts.begin() != kVersionLine.size() || index_pos == 0) {
    // librosbag refuses these itself (no header, or an unindexed bag still being written)
    return;
  }
  if (!starts.count(index_pos)) c.Fail(kVersionLine.size(), "the index position does not start a record");
  for (const auto& [record, chunk_pos] : chunk_infos) {
    if (!chunks.count(chunk_pos)) c.Fail(record, "a chunk info that does not point at a chunk");
  }
}

}  // namespace pushtamp::record
