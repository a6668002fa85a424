// A recording as the camera pair: its JPEGs in recorded order with the recorded exposure times
// (shifted onto this rig's clock), in real time (a late reader skips to the newest due frame,
// as a live camera's newest-wins reader would) or stepped (each call the next frame, and the
// simulated clock moved to its exposure). next() runs on the loop thread; status() anywhere.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "vergence/rig/clock.hpp"
#include "vergence/rig/jpeg_decoder.hpp"
#include "vergence/rig/recording.hpp"
#include "vergence/rig/stereo_camera.hpp"

namespace vergence::rig {

struct ReplayOptions {
  bool realtime = true;  // false: stepped (needs the SimulatedClock)
  bool loop = true;      // start again after the last frame
};

class ReplayStereoCamera final : public StereoCamera {
 public:
  // `stepped_clock` is the rig's clock when stepped (it is moved to each frame's exposure).
  ReplayStereoCamera(std::shared_ptr<const Recording> recording, std::string source,
                     const Clock& clock, SimulatedClock* stepped_clock, ReplayOptions options);

  std::optional<StereoFrame> next(double timeout_s) override;
  StereoCameraStatus status() const override;
  int width() const override { return recording_->width(); }
  int height() const override { return recording_->height(); }
  // The recorded stamps are already the recording rig's exposure estimates; a latency set
  // here would move them off what was recorded, so it is ignored.
  void setLatencyS(int, std::optional<double>) override {}

  // The recorded frame the last next() returned (0-based), for comparing decisions.
  std::optional<std::size_t> lastIndex() const;
  // Every frame played once and not looping: next() returns nullopt from now on.
  bool finished() const;
  // The first frame that could not be decoded, named by file and line; empty when none.
  std::string firstError() const;

 private:
  double dueTime(std::size_t index) const;
  std::optional<StereoFrame> deliver(std::size_t index);
  void wrap();

  std::shared_ptr<const Recording> recording_;
  std::string source_;
  const Clock& clock_;
  SimulatedClock* stepped_clock_;
  ReplayOptions options_;
  // Made again after a frame that fails: TurboJPEG 2.1 keeps part of a failed stream in its
  // handle, and the next good frame would fail on it.
  std::unique_ptr<JpegDecoder> decoder_ = std::make_unique<JpegDecoder>();

  bool started_ = false;
  double base_clock_s_ = 0;  // this clock's time of the first frame, this pass
  std::size_t next_ = 0;     // next frame to hand out
  std::uint64_t sequence_ = 0;

  mutable std::mutex mutex_;  // guards what status() reads
  std::optional<std::size_t> last_;
  bool finished_ = false;
  std::string error_, first_error_;
  std::uint64_t frames_ = 0, dropped_ = 0, passes_ = 0;
  double fps_ = 0, last_time_s_ = -1;
};

}  // namespace vergence::rig
