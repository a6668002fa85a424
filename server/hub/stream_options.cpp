// Names of the stream views as the URLs spell them.
#include "vergence/hub/stream_options.hpp"

namespace vergence::hub {

const char* viewName(View view) {
  switch (view) {
    case View::Left: return "left";
    case View::Right: return "right";
    case View::Stereo: return "stereo";
  }
  return "left";
}

std::optional<View> viewFromName(const std::string& name) {
  for (View view : {View::Left, View::Right, View::Stereo}) {
    if (name == viewName(view)) return view;
  }
  return std::nullopt;
}

}  // namespace vergence::hub
