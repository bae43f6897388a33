// Degradations applied to rendered frames on their way out: optical blur, signal-dependent
// (Poisson-Gaussian) sensor noise, 8-bit quantisation and JPEG compression, in that order. Motion
// blur and frame-rate reduction happen while rendering (temporal supersampling, frame_step).
#pragma once

#include <opencv2/core.hpp>

#include "scenarios/scenario.h"

namespace skiskill {

// True when the options change frames at all.
bool DegradesFrames(const DegradeOptions& options);

// Degrades one 8-bit grey frame in place. Deterministic in (options.seed, frame). Shot noise uses
// the Gaussian approximation of the Poisson law: variance grey / poisson_gain grey levels².
void DegradeFrame(const DegradeOptions& options, int frame, cv::Mat* grey);

}  // namespace skiskill
