#pragma once
// The simulator commands that serve until stopped (sim-valve-terminal,
// sim-camera): SIGINT and SIGTERM are blocked from construction, before the
// server's threads exist, so that only wait() sees them; the old mask comes
// back at destruction.
#include <signal.h>

#include <ctime>

namespace ovicut::cli {

class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~StopSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // Until the first stop signal; each wait is bounded (1 s).
  void wait() const {
    for (;;) {
      timespec ts{1, 0};
      const int sig = sigtimedwait(&set_, nullptr, &ts);
      if (sig == SIGINT || sig == SIGTERM) return;
    }
  }

 private:
  sigset_t set_{}, old_{};
};

}  // namespace ovicut::cli
