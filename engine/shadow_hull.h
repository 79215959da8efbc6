// o^i_j of the paper: what one segment of one sensor's image may hide — the convex hull of the
// segment's measured surface (pulled towards the sensor by the noise margin, at pixel footprints)
// and of everything behind it up to where its rays leave the clip box.
#pragma once

#include "kernels/convex_polytope.h"

namespace cellwatch {

struct ShadowHull {
  ConvexPolytope polytope;  // world frame
  int sensor = -1;          // index of the sensor in the engine's configuration
  int segment = -1;         // index of this hull in its sensor's list
  int link = -1;            // known part whose pixels these are (robot link, or known object after the
                            // links), -1: unknown
  int pixels = 0;           // pixels in the segment
  // The segment's pixel box (inclusive; x_max < x_min: not known, e.g. a hull made elsewhere):
  // scans for its pixels need not look beyond it.
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;
};

}  // namespace cellwatch
