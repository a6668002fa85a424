// Lazy, once-per-option-set JPEG encoding of a published frame.
#include "vergence/hub/hub_frame.hpp"

#include "vergence/hub/view_renderer.hpp"

namespace vergence::hub {

HubFrame::HubFrame(std::uint64_t sequence, const rig::StereoFrame& frame,
                   const loop::Annotations& annotations, std::atomic<std::uint64_t>* encode_counter)
    : sequence_(sequence), frame_(frame), annotations_(annotations), encode_counter_(encode_counter) {}

SharedJpeg HubFrame::jpeg(const StreamOptions& options) const {
  std::shared_ptr<Slot> slot;
  {
    // Only the slot lookup is under the lock, so different option sets encode in parallel.
    std::lock_guard lock(slots_mutex_);
    auto& entry = slots_[options];
    if (!entry) entry = std::make_shared<Slot>();
    slot = entry;
  }
  std::call_once(slot->once, [&] {
    const cv::Mat view = renderView(frame_, annotations_, options);
    if (view.empty()) return;
    slot->bytes = std::make_shared<const JpegBytes>(JpegEncoder::forThisThread().encode(view, options.quality));
    if (encode_counter_ != nullptr) encode_counter_->fetch_add(1);
  });
  return slot->bytes;
}

}  // namespace vergence::hub
