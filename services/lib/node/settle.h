// Holding a service's work back until a burst of samples has passed: what a node needs at a
// start or a reconnection, when the writers it matched send their histories at once. Free of
// the middleware, so that the logic using it is tested without DDS.
//
//   node::Settle settle(300ms, 3s);      // quiet time, and the most it waits
//   settle.Touch(now);                   // a sample arrived
//   if (settle.Done(matched > 0, now)) ...  // the burst is over
#pragma once

#include <chrono>

namespace bionic::node {

// Holds work back until a burst has passed (the histories writers send a newly matched
// reader): done once `quiet` passed without Touch(), or `max` after the start or Restart().
// Each call takes the time (steady clock), so that the logic using it is testable without
// waiting.
class Settle {
 public:
  using Clock = std::chrono::steady_clock;
  Settle(Clock::duration quiet, Clock::duration max, Clock::time_point start = Clock::now())
      : quiet_(quiet), max_(max), start_(start), last_(start) {}
  void Touch(Clock::time_point now = Clock::now()) { last_ = now; }
  // As at a start: what was missed is about to arrive again (a link came back).
  void Restart(Clock::time_point now = Clock::now()) {
    start_ = last_ = now;
    done_ = false;
  }
  // `ready`: the quiet time counts only once it is true (e.g. a writer is matched).
  bool Done(bool ready = true, Clock::time_point now = Clock::now()) {
    if (!done_) done_ = (ready && now - last_ >= quiet_) || now - start_ >= max_;
    return done_;
  }
  // What the last Done() found, without looking at the time again.
  bool done() const { return done_; }

 private:
  Clock::duration quiet_, max_;
  Clock::time_point start_, last_;
  bool done_ = false;
};

}  // namespace bionic::node
