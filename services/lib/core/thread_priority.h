// Lowering the calling thread's scheduling priority, so that a session whose work is long (a
// big grid, a flood of readings) yields the processor to the short work of the others and to
// the services beside it. Linux threads carry their own nice value; an unprivileged process
// can raise it but not lower it again, so a thread lowered stays lowered.
#pragma once

#include <chrono>

namespace bionic {

// The nice value given to the thread of a session found to be heavy (0 is the default, 19 the
// lowest priority): at 10 a runnable thread at 0 gets about nine tenths of a shared core.
inline constexpr int kHeavySessionNice = 10;

// Work on a session's own thread that took at least this long makes the thread heavy.
inline constexpr std::chrono::milliseconds kHeavySessionWork{50};

// Sets the calling thread's nice value to `nice` if it is higher than the thread's own; false
// when the system refuses (the thread keeps its priority).
bool LowerThisThreadPriority(int nice);

// The calling thread's nice value.
int ThisThreadNice();

}  // namespace bionic
