// The synthetic world's slope, in W (docs/contracts.md): the snow plane z = 0 that the renderer
// draws, and the range a scenario's skier may start in (slalom.start_x_m), which must lie on it.
#pragma once

namespace skiskill {

inline constexpr double kSlopeFarX_m = -80;      // the plane's far end, x in W, metres
inline constexpr double kSlopeNearX_m = 14;      // its near end, just before the default camera
inline constexpr double kSlopeHalfWidth_m = 20;  // it spans y in [-20, 20] m

}  // namespace skiskill
