// What a rejected flying pixel becomes. reject_flying_pixels (kernels/depth_filters.h) marks a
// pixel that lies between a nearer and a farther neighbour. That is either a mix of the two sides
// (a time-of-flight ghost in free space) or a real surface seen at a grazing angle (on a steep
// ramp every pixel lies between its neighbours). Downstream, footprint dilation starts every
// footprint at the nearest depth of its 3x3 window, so that a surface reaching into a footprint
// from a neighbour's centre is covered.
//
// A rejected pixel takes its farthest valid neighbour's depth (the background: a ghost's depth
// never spreads to its neighbours) where that cannot make any footprint start farther than the
// pixel's own reading would have: every 3x3 window holding the pixel holds another valid pixel that
// ends up no farther than it. Elsewhere it keeps its reading: the last pixel of a steep ramp or of
// a curved surface's silhouette before the background (whose surface reaches into the background's
// footprints), and a mixed pixel that the background's footprints beyond it would otherwise lose.
// Pixels are decided in raster order; each decision counts the undecided rejected pixels at the
// most they can become, so it holds whatever they become.
//
// Guarantee (exact, tested): for every pixel, the smallest valid depth of its 3x3 window in the
// result is at most the smallest in the raw image, so the filter never makes footprint dilation
// less conservative; valid pixels stay valid; pixels that were not rejected are unchanged.
// Telling a mixed pixel from a real surface at a silhouette is not possible from one image (both
// lie between their neighbours), so a resolution that assumes the mix there loses the surface of
// curved objects' silhouettes. Scalar: it visits the rejected pixels only (a few per cent).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/image_shape.h"

namespace cellwatch {

// `depth`: the raw image; `rejected`: reject_flying_pixels' output for it (NaN where a valid raw
// pixel was rejected, every other pixel as in `depth`), resolved in place. `kept` receives the
// rejected pixels that kept their reading, in raster order (the stage joins their fringe to the
// surface beside it). Returns false, and does nothing, when a buffer does not fit the shape.
// Allocation-free after the first call for an image of this size.
bool resolve_flying_pixels(std::span<const float> depth, const ImageShape& shape, std::vector<float>& rejected,
                           std::vector<std::uint32_t>& kept);

}  // namespace cellwatch
