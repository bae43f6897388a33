// `skiskill fit`'s page server (cpp-httplib, 127.0.0.1 only) over a FitSession (pipeline/fit.h):
// the page (tools/fit_page.h) drags the pelvis, moves the joints' sliders and saves OUT/init.csv.
#pragma once

#include <ostream>

#include "pipeline/fit.h"

namespace skiskill {

// Headless: writes the start pose as init.csv. Serve: serves the page until Quit (or a signal),
// writing on each Save; prints the address to `log` first. Exit status.
int RunFit(const FitRequest& request, std::ostream& log);

}  // namespace skiskill
