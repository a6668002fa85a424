// The seed's distances and the pre-position rule.
#include "vergence/experiment/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace vergence::experiment {

std::vector<double> seedDistancesMm() {
  std::vector<double> d;
  for (int cm = 15; cm <= 50; cm += 5) d.push_back(cm * 10.0);
  for (int cm = 60; cm <= 150; cm += 10) d.push_back(cm * 10.0);
  return d;
}

std::optional<double> prePositionMm(const std::vector<double>& distances_mm, std::size_t index) {
  if (index >= distances_mm.size()) return std::nullopt;
  double previous = distances_mm[distances_mm.size() - 1 - index];
  if (previous < kNearestPrePositionMm) {
    previous = *std::max_element(distances_mm.begin(), distances_mm.end());
  }
  if (std::abs(previous - distances_mm[index]) < 1.0) return std::nullopt;
  return previous;
}

std::vector<double> parseDistancesCm(const std::string& text) {
  if (text == "seed") return seedDistancesMm();
  std::vector<double> mm;
  std::stringstream items(text);
  std::string item;
  while (std::getline(items, item, ',')) {
    std::size_t used = 0;
    double cm = 0;
    try {
      cm = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (item.empty() || used != item.size() || !std::isfinite(cm)) {
      throw std::invalid_argument("\"" + item + "\" is not a distance in centimetres");
    }
    mm.push_back(cm * 10.0);
  }
  if (mm.empty()) throw std::invalid_argument("no distances given");
  return mm;
}

std::string distancesProblem(const std::vector<double>& distances_mm) {
  if (distances_mm.empty()) return "give at least one distance";
  if (distances_mm.size() > 64) return "at most 64 distances";
  for (double d : distances_mm) {
    if (!std::isfinite(d) || d < 50 || d > 10000) {
      std::ostringstream why;
      why << d / 10.0 << " cm is outside 5 cm to 10 m";
      return why.str();
    }
  }
  return {};
}

}  // namespace vergence::experiment
