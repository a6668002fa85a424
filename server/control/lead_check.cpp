// The least-squares gain of a pursuit's aim ahead, from the track measured afterwards.
#include "vergence/control/lead_check.hpp"

#include <algorithm>

namespace vergence::control {

void LeadCheck::reset() { *this = LeadCheck(); }

void LeadCheck::aimed(double from_s, const cv::Vec3d& from_mm, double to_s, const cv::Vec3d& lead_mm) {
  if (!(to_s > from_s)) return;  // no lead: nothing to check
  pending_.push_back({from_s, from_mm, to_s, lead_mm});
}

void LeadCheck::measured(double time_s, const cv::Vec3d& position_mm) {
  if (!track_.empty() && time_s <= track_.back().time_s) return;  // an older frame: as of then
  track_.push_back({time_s, position_mm});
  while (!pending_.empty() && pending_.front().to_s <= time_s) {
    const Aim aim = pending_.front();
    pending_.pop_front();
    // The measurements either side of the time aimed at; none before it (the aim was made from
    // a track that has since been forgotten): unchecked.
    auto after = std::find_if(track_.begin(), track_.end(),
                              [&](const Point& p) { return p.time_s >= aim.to_s; });
    if (after == track_.begin() || after == track_.end()) continue;
    const Point& b = *after;
    const Point& a = *std::prev(after);
    const double span = b.time_s - a.time_s;
    const double w = span > 0 ? (aim.to_s - a.time_s) / span : 1.0;
    const cv::Vec3d there = a.position_mm + w * (b.position_mm - a.position_mm);
    checks_.push_back({aim.lead_mm, there - aim.from_mm});
    while (static_cast<int>(checks_.size()) > kWindow) checks_.pop_front();
  }
  // Keep the measurements the pending aims may still need (the one before the oldest aim's
  // time on).
  const double oldest = pending_.empty() ? time_s : pending_.front().from_s;
  while (track_.size() > 2 && track_[1].time_s <= oldest) track_.pop_front();
}

cv::Vec3d LeadCheck::gain() const {
  cv::Vec3d g(0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    double ad = 0, dd = 0;
    for (const Check& c : checks_) {
      ad += c.actual_mm[i] * c.predicted_mm[i];
      dd += c.predicted_mm[i] * c.predicted_mm[i];
    }
    if (dd > 0) g[i] = std::clamp(ad / dd, 0.0, 1.0);
  }
  return g;
}

}  // namespace vergence::control
