// Lowering the calling thread's scheduling priority, so that a session whose work is long (a
// big grid, a flood of readings) yields the processor to the short work of the others and to
// the services beside it. Linux threads carry their own scheduling class and nice value, and
// threads they start inherit both. An unprivileged process can lower them but not raise them
// again, so a thread lowered stays lowered: work that should run at full priority again goes
// to another thread (the kriging service's session workers, the planner's lanes).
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
// Pieces of work in a row, each longer than the pause before it, that make a session heavy.
inline constexpr int kBusyPiecesForHeavy = 10;

// Whether a session's work is heavy: a piece that took kHeavySessionWork or more makes it so, and
// so do kBusyPiecesForHeavy pieces in a row that each took longer than the pause before them
// (many short updates back to back keep a core busy as one long one does). kLightAfterShortWork
// short pieces in a row, each after a pause at least as long as itself, make it light again.
// Not thread-safe.
class HeavyWork {
 public:
  using Duration = std::chrono::steady_clock::duration;
  // After a piece of work that took `took`, started `pause` after the one before it ended.
  // `telling`: whether the piece says anything of the session's load (a planner's small work
  // between its plans does not).
  void Record(Duration took, Duration pause, bool telling = true) {
    if (took >= kHeavySessionWork) {
      Become(true);
      return;
    }
    if (!telling) return;
    const bool busy = pause < took;
    if (heavy_) {
      short_in_a_row_ = busy ? 0 : short_in_a_row_ + 1;
      if (short_in_a_row_ >= kLightAfterShortWork) Become(false);
    } else {
      busy_in_a_row_ = busy ? busy_in_a_row_ + 1 : 0;
      if (busy_in_a_row_ >= kBusyPiecesForHeavy) Become(true);
    }
  }
  bool heavy() const { return heavy_; }

 private:
  void Become(bool heavy) {
    heavy_ = heavy;
    short_in_a_row_ = busy_in_a_row_ = 0;
  }

  bool heavy_ = false;
  int short_in_a_row_ = 0;  // while heavy: short pieces after pauses, since the last busy one
  int busy_in_a_row_ = 0;   // while light: pieces longer than their pause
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
