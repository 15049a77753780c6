// Lowering the calling thread's scheduling priority, so that a session whose work is long (a
// big grid, a flood of readings) yields the processor to the short work of the others and to
// the services beside it. Linux threads carry their own scheduling class and nice value, and
// threads they start inherit both. An unprivileged process can lower them but not raise them
// again, so a thread lowered stays lowered: work that should run at full priority again goes
// to another thread (kriging/session_worker.h).
#pragma once

#include <chrono>

namespace bionic {

// The nice value given to the thread of a session found to be heavy (0 is the default, 19 the
// lowest priority). The idle class already puts it behind every normal thread; the nice value
// stands in where the system refuses the class.
inline constexpr int kHeavySessionNice = 10;

// Work on a session's own thread that took at least this long makes the session heavy.
inline constexpr std::chrono::milliseconds kHeavySessionWork{50};
// A heavy session whose work then took less than kHeavySessionWork this many times in a row is
// light again (one long rebuild does not make a session heavy for good).
inline constexpr int kLightAfterShortWork = 3;

// Whether a session's work is heavy: a piece that took kHeavySessionWork or more makes it so, and
// kLightAfterShortWork short pieces in a row make it light again. Not thread-safe.
class HeavyWork {
 public:
  // After a piece of work that took `took`. `telling`: whether a short piece says anything
  // (a planner's small work between its plans does not).
  void Record(std::chrono::steady_clock::duration took, bool telling = true) {
    if (took >= kHeavySessionWork) {
      heavy_ = true;
      short_in_a_row_ = 0;
    } else if (heavy_ && telling && ++short_in_a_row_ >= kLightAfterShortWork) {
      heavy_ = false;
      short_in_a_row_ = 0;
    }
  }
  bool heavy() const { return heavy_; }

 private:
  bool heavy_ = false;
  int short_in_a_row_ = 0;  // while heavy: short pieces since the last long one
};

// Moves the calling thread to the idle scheduling class (SCHED_IDLE: it runs when no normal
// thread wants the processor, and a normal thread that wakes takes the processor from it at
// once) with nice value `nice` if that is higher than its own. False when the system refuses
// both (the thread keeps its priority).
bool LowerThisThreadPriority(int nice);

// The calling thread's nice value.
int ThisThreadNice();
// Whether the calling thread is in the idle scheduling class.
bool ThisThreadIsIdleClass();

}  // namespace bionic
