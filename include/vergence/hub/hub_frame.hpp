// One published stereo frame with what the loop saw in it, and its JPEGs: each option set is
// encoded at most once, on first demand, and shared by every client that asks for it.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

#include "vergence/hub/jpeg_encoder.hpp"
#include "vergence/hub/stream_options.hpp"
#include "vergence/loop/frame_sink.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::hub {

using SharedJpeg = std::shared_ptr<const JpegBytes>;

class HubFrame {
 public:
  HubFrame(std::uint64_t sequence, const rig::StereoFrame& frame, const loop::Annotations& annotations,
           std::atomic<std::uint64_t>* encode_counter);

  std::uint64_t sequence() const { return sequence_; }
  const rig::StereoFrame& frame() const { return frame_; }
  const loop::Annotations& annotations() const { return annotations_; }
  // The exposure time of the view's own eye on the rig's clock; a stereo view carries the left's.
  double timestampS(View view) const {
    return view == View::Right ? frame_.right.timestamp_s : frame_.left.timestamp_s;
  }

  // The JPEG for these options; the first caller encodes, concurrent callers wait for it.
  // Null when the asked eye has no image.
  SharedJpeg jpeg(const StreamOptions& options) const;

 private:
  struct Slot {
    std::once_flag once;
    SharedJpeg bytes;
  };

  std::uint64_t sequence_;
  rig::StereoFrame frame_;
  loop::Annotations annotations_;
  std::atomic<std::uint64_t>* encode_counter_;
  mutable std::mutex slots_mutex_;
  mutable std::map<StreamOptions, std::shared_ptr<Slot>> slots_;
};

}  // namespace vergence::hub
