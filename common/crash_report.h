// A crash that says where it happened: on SIGSEGV, SIGBUS, SIGFPE, SIGILL or SIGABRT the program
// writes the signal, the faulting address and a backtrace to stderr, then dies of the same signal
// (its exit status is unchanged: -11 to a parent for a segmentation fault). A crash is a bug; the
// report is what lets one seen on another machine (CI) be found without reproducing it there.
// The partial output of the crashed command stays in its staging folder, which the next command
// writing beside it removes (common/output_folder.h); the previous output is untouched.
#pragma once

#include <string>

namespace skiskill {

// Call once in main, before any thread starts. Not installed under AddressSanitizer or
// ThreadSanitizer, whose own reports are better: returns whether it was installed.
bool InstallCrashReport();

// The report's first line for a signal at a faulting address (null: none known), e.g.
// "skiskill: crashed: signal 11 (SIGSEGV) at address 0x10". For tests.
std::string CrashReportHeadline(int signal_number, const void* address);

}  // namespace skiskill
