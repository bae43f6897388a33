#include "common/crash_report.h"

#include <execinfo.h>
#include <signal.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>

namespace skiskill {
namespace {

constexpr int kCrashSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};

const char* SignalName(int signal_number) {
  switch (signal_number) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGABRT:
      return "SIGABRT";
    default:
      return "?";
  }
}

// Async-signal-safe formatting: into a caller's buffer, no allocation, no locale.
class Line {
 public:
  void Add(const char* text) {
    while (*text && size_ + 1 < sizeof(buffer_)) buffer_[size_++] = *text++;
    buffer_[size_] = '\0';
  }
  // `value` in `base` (10 or 16), most significant digit first.
  void AddUnsigned(std::uintptr_t value, unsigned base) {
    char text[24];
    int n = sizeof(text) - 1;
    text[n] = '\0';
    do {
      text[--n] = "0123456789abcdef"[value % base];
      value /= base;
    } while (value);
    Add(text + n);
  }
  const char* c_str() const { return buffer_; }
  size_t size() const { return size_; }

 private:
  char buffer_[256] = {};
  size_t size_ = 0;
};

Line Headline(int signal_number, const void* address) {
  Line line;
  line.Add("skiskill: crashed: signal ");
  line.AddUnsigned(static_cast<std::uintptr_t>(signal_number), 10);
  line.Add(" (");
  line.Add(SignalName(signal_number));
  line.Add(")");
  if (signal_number != SIGABRT && address) {
    line.Add(" at address 0x");
    line.AddUnsigned(reinterpret_cast<std::uintptr_t>(address), 16);
  }
  return line;
}

void WriteAll(const char* text, size_t size) {
  while (size > 0) {
    const ssize_t written = write(STDERR_FILENO, text, size);
    if (written <= 0) return;
    text += written;
    size -= static_cast<size_t>(written);
  }
}

void WriteText(const char* text) { WriteAll(text, std::strlen(text)); }

void OnCrash(int signal_number, siginfo_t* info, void*) {
  // si_code <= 0: sent by kill() or raise(), where si_addr holds no address.
  const bool sent = !info || info->si_code <= 0;
  Line headline = Headline(signal_number, sent ? nullptr : info->si_addr);
  if (sent) headline.Add(", sent by a process (kill or raise), not a fault");
  WriteText("\n");
  WriteAll(headline.c_str(), headline.size());
  WriteText(
      "\nThis is a bug in skiskill; please report it with the lines below. The partial output is "
      "left in its staging folder (removed by the next command writing there); the previous "
      "output is as it was.\nbacktrace (addresses resolve with addr2line -f -C -e skiskill "
      "OFFSET):\n");
  void* frames[64];
  const int count = backtrace(frames, 64);
  backtrace_symbols_fd(frames, count, STDERR_FILENO);
  // Die of the same signal, so that the parent sees what happened.
  signal(signal_number, SIG_DFL);
  raise(signal_number);
}

}  // namespace

std::string CrashReportHeadline(int signal_number, const void* address) {
  return Headline(signal_number, address).c_str();
}

bool InstallCrashReport() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return false;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
  return false;
#endif
#endif
  // backtrace() loads libgcc_s on its first call, which allocates: not in the handler.
  void* warm[1];
  backtrace(warm, 1);
  // An alternate stack, so that a stack overflow in the main thread is reported too.
  static char alternate_stack[64 * 1024];
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof(alternate_stack);
  sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_sigaction = OnCrash;
  action.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&action.sa_mask);
  for (int signal_number : kCrashSignals) sigaction(signal_number, &action, nullptr);
  return true;
}

}  // namespace skiskill
