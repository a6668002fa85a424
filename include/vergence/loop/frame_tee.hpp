// One FrameSink that hands each frame to several (the frame hub and the recorder), in order,
// on the loop's thread. Each sink must return at once, as FrameSink asks.
#pragma once

#include <vector>

#include "vergence/loop/frame_sink.hpp"

namespace vergence::loop {

class FrameTee final : public FrameSink {
 public:
  explicit FrameTee(std::vector<FrameSink*> sinks) : sinks_(std::move(sinks)) {}
  void publish(const rig::StereoFrame& frame, const Annotations& annotations) override {
    for (FrameSink* sink : sinks_) sink->publish(frame, annotations);
  }

 private:
  std::vector<FrameSink*> sinks_;
};

}  // namespace vergence::loop
