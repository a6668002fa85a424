// Whether a source's JPEG bytes can be passed on as they came (recordings, streams) or must be
// encoded again: the V4L2 reader and the MJPEG-over-HTTP reader ask the same question.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vergence::rig {

// True when a JPEG carries its own Huffman tables (a DHT segment before the scan). UVC cameras'
// MJPEG often leaves them out (the standard tables are implied); decoders cope, but a browser
// shown the bytes as they came does not, so such a frame is not passed on as its own JPEG.
bool jpegHasHuffmanTables(const std::uint8_t* data, std::size_t size);

}  // namespace vergence::rig
