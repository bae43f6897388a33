// `skiskill fit`'s page server (cpp-httplib, 127.0.0.1 only) over a FitSession (pipeline/fit.h):
// the page (tools/fit_page.h) drags the pelvis, moves the joints' sliders, refines and saves
// OUT/init.csv.
#pragma once

#include <ostream>

#include "pipeline/fit.h"

namespace skiskill {

// Headless: refines the start pose against the frame's silhouette (unless request.refine is
// false) and writes it as init.csv; a refined pose whose silhouette IoU stays below the tracker's
// refusal (TrackerOptions::refuse_initial_iou) is refused (RunError: nothing written). Serve:
// serves the page until Quit (or a signal), writing on each Save; prints the address to `log`
// first. Exit status.
int RunFit(const FitRequest& request, std::ostream& log);

}  // namespace skiskill
