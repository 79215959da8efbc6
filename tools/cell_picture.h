// A cycle drawn as `cellwatch picture` draws it: a top view (x right, y up) and a side view (x
// right, z up) of the surveilled space, sensors, true objects, fused objects coloured by their
// class (ObjectClass), known volumes and safety zones, each view with a scale bar, and a legend.
// `explain` draws the same with the object it explains marked.
#pragma once

#include "tools/raster.h"
#include "tools/simulated_cycle.h"

namespace cellwatch::tools {

struct CellPictureOptions {
  int size = 900;          // the views' longer side (their common width or the top view's height), pixels
  int marked_object = -1;  // a fused object to mark (outline and label), -1: none
};

Raster draw_cell(const SimulatedCycle& cycle, const CellPictureOptions& options);

// The legend's words for a fused object's class, and its colour.
Rgb class_colour(ObjectClass c);

}  // namespace cellwatch::tools
