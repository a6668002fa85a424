// The seed's depth protocol as data and rules, pure: its 18 distances, and where the target
// goes before each sample so that every sample is reached from a dissimilar fixation.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace vergence::experiment {

// 15 to 50 cm in 5 cm steps, then 60 to 150 cm in 10 cm steps (millimetres).
std::vector<double> seedDistancesMm();

// A pre-position closer than this is replaced by the list's far end.
inline constexpr double kNearestPrePositionMm = 300;

// Before the sample at `index` the target stands at the reversed list's distance
// (distances[n - 1 - index]), or at the list's far end (its largest distance) when that is
// closer than 30 cm. nullopt when that is the test distance itself: the sample is then
// reached from the one before it.
std::optional<double> prePositionMm(const std::vector<double>& distances_mm, std::size_t index);

// Distances in centimetres as "15,20,30" (or "seed" for the seed's list), in millimetres.
// Throws std::invalid_argument naming the item that is not a distance.
std::vector<double> parseDistancesCm(const std::string& text);
// Empty when the list is usable (1 to 64 distances, each from 5 cm to 10 m), else why not.
std::string distancesProblem(const std::vector<double>& distances_mm);

}  // namespace vergence::experiment
