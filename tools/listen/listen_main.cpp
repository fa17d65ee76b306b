// taskrec-listen ADDRESS [--count N] [--idle-seconds S] [--remote]: prints the runtime's events as they
// arrive over a datagram socket, and each gap in their `seq` on stderr.
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "tools/listen/listener.hpp"

namespace {

const char* kUsage =
    "usage: taskrec-listen udp://127.0.0.1:PORT|unix:PATH [--count N] [--idle-seconds S] [--remote]\n"
    "  prints each event line that arrives; a gap in the events' seq goes to stderr\n"
    "  --count N         stop after N lines (default: run until Ctrl-C or SIGTERM)\n"
    "  --idle-seconds S  stop when nothing came for S seconds, S in [1, 86400]\n"
    "  --remote          allow an address that is not loopback\n"
    "exit status: 0 done, 2 a bad option or an address that cannot be bound\n";

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) { g_stop = 1; }

// A whole decimal number in [lo, hi], else a message naming the option and exit 2.
bool number(const std::string& option, const std::string& text, unsigned long long lo, unsigned long long hi,
            unsigned long long& out) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] == '-' || *end != '\0' || errno != 0 || v < lo || v > hi) {
    std::cerr << "taskrec-listen: " << option << " " << text.substr(0, 40) << ": expected a whole number in [" << lo
              << ", " << hi << "]\n";
    return false;
  }
  out = v;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string address;
  unsigned long long count = 0, idle_seconds = 0;
  bool remote = false;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if ((a == "--count" || a == "--idle-seconds") && k + 1 >= args.size()) {
      std::cerr << "taskrec-listen: " << a << " needs a value\n" << kUsage;
      return 2;
    }
    if (a == "--count") {
      if (!number(a, args[++k], 1, ~0ull, count)) return 2;
    } else if (a == "--idle-seconds") {
      if (!number(a, args[++k], 1, 86400, idle_seconds)) return 2;
    } else if (a == "--remote") {
      remote = true;
    } else if (address.empty() && !a.empty() && a[0] != '-') {
      address = a;
    } else {
      std::cerr << "taskrec-listen: unknown argument `" << a.substr(0, 80) << "`\n" << kUsage;
      return 2;
    }
  }
  if (address.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  taskrec::tools::EventListener listener;
  try {
    listener.open(address, remote);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;  // no SA_RESTART: poll() returns on the signal
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  const int timeout_ms = idle_seconds ? static_cast<int>(idle_seconds * 1000) : 250;
  unsigned long long lines = 0;
  while (!g_stop && (count == 0 || lines < count)) {
    const auto text = listener.receive(timeout_ms);
    if (!text) {
      if (idle_seconds) break;
      continue;
    }
    ++lines;
    std::cout << *text;
    if (text->empty() || text->back() != '\n') std::cout << '\n';
    std::cout.flush();
    if (const auto gap = listener.follow(*text)) {
      std::cerr << "taskrec-listen: gap: seq " << gap->got << " came, " << gap->expected << " was due";
      if (gap->got > gap->expected) std::cerr << " (" << gap->got - gap->expected << " lost)";
      std::cerr << "\n";
    }
  }
  std::cerr << "taskrec-listen: " << listener.received() << " received, " << listener.lost() << " lost\n";
  return 0;
}
