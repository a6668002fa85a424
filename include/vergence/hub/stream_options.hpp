// What a stream or snapshot client asks for: which view, JPEG quality, scaled width, overlay.
// Each distinct option set is encoded once per frame, however many clients share it.
#pragma once

#include <compare>
#include <optional>
#include <string>

namespace vergence::hub {

enum class View { Left = 0, Right = 1, Stereo = 2 };

const char* viewName(View view);
std::optional<View> viewFromName(const std::string& name);

struct StreamOptions {
  View view = View::Left;
  int quality = 80;     // 1..100, TurboJPEG's scale
  int width = 0;        // 0: native; else scaled to this width, aspect kept
  bool overlay = false; // face boxes, image centre cross, depth
  auto operator<=>(const StreamOptions&) const = default;
};

}  // namespace vergence::hub
