// A JPEG's segments walked up to the scan, looking for its Huffman tables.
#include "vergence/rig/jpeg_tables.hpp"

namespace vergence::rig {

bool jpegHasHuffmanTables(const std::uint8_t* data, std::size_t size) {
  if (data == nullptr || size < 4 || data[0] != 0xFF || data[1] != 0xD8) return false;
  // Segments after SOI: FF, a marker, a big-endian length that counts itself.
  std::size_t at = 2;
  while (at + 4 <= size) {
    if (data[at] != 0xFF) return false;
    const std::uint8_t marker = data[at + 1];
    if (marker == 0xFF) {  // fill byte before a marker
      ++at;
      continue;
    }
    if (marker == 0xC4) return true;   // DHT
    if (marker == 0xDA) return false;  // SOS: the scan starts without them
    const std::size_t length = static_cast<std::size_t>(data[at + 2]) << 8 | data[at + 3];
    if (length < 2) return false;
    at += 2 + length;
  }
  return false;
}

}  // namespace vergence::rig
