#pragma once
// The frame size wherever none is given: windows, the renderer's target,
// the planner's on-screen sizes and the command line's --size. No GL here:
// the planner reads it.
#include <string>

namespace lucent {

inline constexpr int kDefaultWidth = 800, kDefaultHeight = 480;

// "800x480", as --size takes it.
inline std::string defaultSizeText() { return std::to_string(kDefaultWidth) + "x" + std::to_string(kDefaultHeight); }

}  // namespace lucent
