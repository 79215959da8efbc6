// One cycle's budget of geometric operations (issue 9): clip operations (a polytope intersected
// with a hull, a box or a half-space) and convex differences (one piece of p \ c per face that cuts
// it), shared by fusion, fragment groups, the known space's containment tests and the distance
// stage. Each stage asks for what it wants to spend and pays what it spent; what cannot be paid
// is replaced by a conservative fallback (a cover, a group not formed, an object not recognised as
// the robot, a pair counted by its whole object's distance), counted here by kind. So the work of
// a cycle is bounded by limit() for every input, and the cycle stays safe or conservatively unsafe.
#pragma once

#include <algorithm>

namespace cellwatch {

class WorkBudget {
 public:
  // The conservative replacements, by the stage that took them.
  struct Fallbacks {
    int covers = 0;    // fusion: partial tuples emitted unrefined (FusedObject::cover)
    int groups = 0;    // fragment groups not formed (their pieces stay apart: exact, more objects)
    int tests = 0;     // objects whose containment test ran out (counted whole: not the robot)
    int pairs = 0;     // (zone, object) pairs counted nearer than their unexplained rest may be
    int total() const { return covers + groups + tests + pairs; }
  };

  explicit WorkBudget(int limit);  // limit >= 1, else ConfigError

  // A new cycle: nothing spent, no fallback.
  void reset() {
    spent_ = 0;
    fallbacks_ = {};
  }
  int limit() const { return limit_; }
  int spent() const { return spent_; }
  int left() const { return limit_ - spent_; }
  // What a stage may spend while leaving `reserve` for the stages after it (at least 0).
  int allowance(int reserve) const { return std::max(0, left() - reserve); }
  // Takes n units if that many are left (true), else nothing (false).
  bool pay(int n) {
    if (n > left()) return false;
    spent_ += n;
    return true;
  }
  // Records n units a stage spent within what it asked for (n <= left(): the caller kept count;
  // not clamped, so a miscount shows as spent() > limit()).
  void charge(int n) { spent_ += n; }
  Fallbacks& fallbacks() { return fallbacks_; }
  const Fallbacks& fallbacks() const { return fallbacks_; }

 private:
  int limit_;
  int spent_ = 0;
  Fallbacks fallbacks_;
};

}  // namespace cellwatch
