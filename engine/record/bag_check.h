#pragma once

// the record structure of a ros bag (format 2.0), checked before librosbag reads it: librosbag
// trusts the lengths and offsets in the file (a corrupt header length makes it allocate up to
// 4 GB, an index offset past its chunk makes it read past its buffer). see docs/record.md.
#include <string>

namespace pushtamp::record {

// throws pushtamp::Error naming `file` and the byte offset of the first record that is wrong.
// checked: the version line; every record's header and data lengths and header fields; the bag
// header's index position; chunk compressions and sizes (at most 256 MiB uncompressed); the
// records inside each chunk (decompressed here too: lz4 through roslz4, bz2 through libbz2, as
// librosbag does); index entries (each at a record of its chunk); chunk infos (pointing at
// chunks). not checked: the message bodies (roscpp's deserialisation checks their lengths).
void CheckBagStructure(const std::string& bytes, const std::string& file);

}  // namespace pushtamp::record
