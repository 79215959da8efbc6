// Steps A1–A3 (and their twin for the known objects, step B) for one sensor: depth image → shadow
// hulls. Two passes share the sensor's precomputed geometry (ray/box clip, corner rays):
//  - the virtual pass pulls the robot's virtual depth image towards the sensor by the known margin
//    and turns it into one segment per link and its hulls: the per-sensor pieces of the known
//    volumes;
//  - the real pass filters the measured image, classifies every pixel's ray inside the clip box
//    (kernels/shadow_interval.h), splits off the robot: a real pixel takes link L as its segment key
//    when the virtual image shows L there and the real occupied interval starts no nearer than the
//    virtual one, so its shadow lies inside L's virtual shadow (the robot's own fused pieces then
//    fall inside the known volumes). Hidden rays (invalid pixels, occluders in front of the box)
//    form segments of their own. Segments → one shadow hull each.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/shadow_hull.h"
#include "engine/shadow_hull_builder.h"
#include "kernels/depth_filters.h"
#include "kernels/depth_pool.h"
#include "kernels/image_window.h"
#include "kernels/reusable_list.h"
#include "kernels/segment_labels.h"
#include "kernels/shadow_interval.h"
#include "sensors/sensor.h"

namespace cellwatch {

class SensorStage {
 public:
  struct Config {
    // The measured range r is pulled towards the sensor by noise_margin + noise_margin_per_m * r
    // (sensor noise grows with distance).
    float noise_margin = 0.03f;
    float noise_margin_per_m = 0.0f;
    // The robot's virtual range r is pulled towards the sensor by known_margin +
    // known_margin_per_m * r: sensor noise plus calibration error, so that the real robot's pixels
    // (pulled by the noise margin) start no nearer than the virtual ones and are recognised as the
    // robot. Must exceed the noise margin at every range: known_margin > noise_margin and
    // known_margin_per_m >= noise_margin_per_m. The margin between the two is the measurement error
    // up to which a robot pixel is still recognised.
    float known_margin = 0.08f;
    float known_margin_per_m = 0.0f;
    // Flying (mixed) pixels of time-of-flight sensors lie between a foreground edge and the
    // background. Found by kernels/depth_filters.h's rule, they take their background neighbour's
    // depth where footprint dilation covers what they may hold without them, and keep their
    // reading elsewhere (kernels/flying_pixel_resolution.h: the filter never makes a footprint
    // start farther than the raw image would).
    bool reject_flying_pixels = false;
    FlyingPixelConfig flying_pixels;
    bool mean_filter = false;
    DepthMeanConfig mean;
    // Speck removal (the role of the paper's 3x3 open): the whole image is split into
    // depth-continuous components (4-adjacent valid pixels within the segmentation's depth jump;
    // invalid pixels with invalid ones). A component of fewer than speck_pixels pixels that lies
    // in front of everything around it (every neighbour a farther valid measurement) is a speck —
    // an outlier in free space, an isolated dropout — which would otherwise be an obstacle (a
    // dropout's whole ray is occupied). Fragments next to something nearer, flying pixels beside
    // a foreground edge and objects crossing the clip box (judged on the whole image) are kept.
    // Applied to pixels that are not the robot's; a speck inside the robot's silhouette reverts
    // to the robot (near depth clamped to the virtual one), elsewhere it is removed. Likewise a
    // component of fewer unknown pixels wholly surrounded by known pixels (a robot pixel measured
    // too near) joins the known part around it. An object whose whole view in a sensor is smaller
    // than speck_pixels is removed too: with the default 4 this is below the 3-footprint
    // detection capability. 0 turns both off.
    int speck_pixels = 4;
    // Footprint dilation (kernels/footprint_dilation.h): each pixel's occupied interval starts no
    // farther than its 3x3 neighbours' — objects reaching into a footprint past its centre ray are
    // covered. Switching it off trades that guarantee for one pixel of tightness.
    bool dilate_footprints = true;
    // Extra 3x3 dilations of the virtual (known) image beyond the real image's: sensors blur
    // silhouettes (time-of-flight pixels mix foreground and background across an edge), so the
    // robot's real silhouette can be a pixel larger than its virtual one. One extra pass lets the
    // known volumes absorb that; it lets them reach one more footprint around known bodies.
    int extra_known_dilations = 1;
    // Surfaces may come nearer inside a footprint than at any of the 3x3 centre samples (a convex
    // peak such as a box corner or a sphere's apex between rays). Every near depth is pulled
    // towards the sensor by this many footprint widths at its depth (depth / focal length): a
    // surface whose depth changes by at most footprint_slope per footprint width is covered
    // (1: faces up to 45 degrees from facing the sensor). Applied alike to real and virtual images.
    double footprint_slope = 1.0;
    Labeller::Config segmentation{.jump_abs = 0.1f, .jump_rel = 0.02f};
    bool invalid_is_empty = false;  // UNSAFE: see ShadowConfig
    ShadowHullBuilder::Config hull;
    // Virtual (known) hulls from fewer near points (ShadowHullBuilder's slack, metres in the depth
    // convention): the virtual image is pulled by the known margin less 2 x this, and its hulls'
    // kept near points by 2 x this more. Each virtual hull then holds its pixels' shadows and lies
    // within the exact hull at the known margin: the known space does not grow. The price is the
    // match tolerance: a real robot pixel is recognised up to 2 x this less measurement error. At
    // most a quarter of known_margin - noise_margin is used.
    double known_hull_slack = 0.002;
    // Adjacent real pixels keyed to one virtual segment are one real segment whatever their depths
    // (noise and depth steps along a body would split it into fragments): each such pixel's shadow
    // lies in the virtual segment's, so the hull of the joined fragments still does, and it holds
    // theirs. Fewer known-body hulls, fewer tuples in fusion.
    bool join_known_segments = true;
    // Watch the camera in pool x pool pixel blocks (high-resolution sensors): the real image is
    // filtered at the camera's resolution (flying pixels, mean), then each block reads the nearest
    // filtered reading of its pixels, or is invalid when any is (kernels/depth_pool.h); the
    // virtual image's blocks read their nearest body pixel. Every later step runs on the blocks,
    // as for a camera of the pooled resolution (Sensor::pooled): a 640x480 camera at 4 costs about
    // what a 160x120 one does. Conservative (each block's shadow holds its pixels' shadows); the
    // detection capability (3 footprints in every sensor) and the band around known bodies in
    // which something may hide are then counted in blocks. The virtual image gets no mean (the
    // nearest of a block's noise-free pixels is what the real block's nearest filtered pixel
    // measures); a kept flying pixel's fringe joins its surface at its block (fringe_joined).
    int pool = 1;
  };

  enum class Status { ok, frame_size, hull_failed };

  struct Input {
    // The camera's resolution: the sensor's, or pool times it per side.
    std::span<const float> depth;             // real image
    std::span<const float> virtual_depth;     // robot's virtual image (not pulled); empty: none
    std::span<const std::int32_t> virtual_links;  // link per virtual pixel (-1: none)
  };
  struct Output {
    ReusableList<ShadowHull> hulls;          // from the real image
    ReusableList<ShadowHull> known_hulls;    // from the virtual image, one or more per link
    int hidden_pixels = 0;                   // real pixels whose whole in-box ray is occupied
    int robot_pixels = 0;                    // real pixels attributed to a robot link
    int speck_pixels = 0;                    // real pixels removed (or given to the robot) as specks
  };

  SensorStage(const Sensor& sensor, int sensor_index, const Aabb& clip_box, const Config& config);

  Status run(const Input& input, Output& out);

  const Sensor& sensor() const { return sensor_; }  // as watched (pooled when pool > 1)
  int pool() const { return config_.pool; }
  // With pool > 1, the last frame as watched: filtered, then pooled (for explanations); empty
  // with pool 1 (the frame is the caller's).
  std::span<const float> pooled_depth() const { return pooled_; }
  // The last real pass's intermediate images (for pictures and tests).
  const ShadowIntervals& intervals() const { return real_; }
  std::span<const float> near_depth() const { return real_near_; }  // after dilation
  std::span<const std::int32_t> labels() const { return labels_; }
  // The last virtual pass's known near depths and links, after dilation (full images).
  std::span<const float> virtual_near_depth() const { return virtual_near_; }
  std::span<const std::int32_t> virtual_link_ids() const { return virtual_links_; }

 private:
  // The steps of run(), in order.
  Status virtual_pass(const Input& in, Output& out);
  // The virtual pass's per-pixel steps (mean, intervals, masking, dilations) on the compact window
  // around the known bodies' pixels; returns the window.
  ImageWindow known_near_depths(const Input& in);
  // The window's results into the full images (none outside it).
  void place_known_window(const ImageWindow& win);
  std::span<const float> filter_real(std::span<const float> depth);  // flying pixels, mean
  // Small depth-continuous components in front of everything around them are removed, small
  // unknown components enclosed by known pixels join them (see speck_pixels).
  void remove_specks(std::span<const float> depth, bool with_robot, Output& out);
  void join_known_holes(Output& out);
  // With pool > 1: the frame, filtered and pooled, and the virtual image pooled (into the
  // stage's buffers); returns the pooled real depth.
  std::span<const float> pool_real(std::span<const float> filtered);
  Input pool_virtual(const Input& in);
  // Segment keys of the dilated real image: the virtual segment where the pixel is a known body's,
  // else unknown or hidden.
  void key_real_pixels(bool with_robot, Output& out);
  // The factor that pulls near depths by footprint_slope (ShadowConfig::near_keep).
  float near_keep() const;
  // The real pass's second continuity image: the dilated near depths, with the fringe of kept
  // flying pixels at the depth of the surface beside them (empty when there is none).
  std::span<const float> fringe_joined();
  // Consecutive runs of `segments` of about equal pixels, one per builder (run_end_); returns
  // their count.
  size_t split_into_runs(std::span<const Segment> segments);
  // Segments the occupied pixels of `near` by continuity of `near` or of `t_also` (when given),
  // split by `key` (with key_hulls, the real pass, adjacent pixels of one known key joined), and
  // builds one hull per segment. A hull's link is its key (>= 0), or with key_hulls the link of
  // key_hulls[key - 1].
  // pull: the builder's (the virtual pass's, from known_hull_slack).
  Status segment_and_hull(std::span<const float> near, std::span<const float> t_also, std::span<const std::int32_t> key,
                          const ReusableList<ShadowHull>* key_hulls, ReusableList<ShadowHull>& hulls, double pull);

  const Sensor& sensor_;
  int index_;
  Config config_;
  ImageShape shape_;         // as watched
  ImageShape camera_shape_;  // the frames': shape_ times pool per side
  DepthPooler pooler_;
  std::vector<float> pooled_, pooled_virtual_;  // pool > 1: this cycle's pooled images
  std::vector<std::int32_t> pooled_links_;
  RayBoxClip clip_;  // the rays' [t_in, t_out] in the box: fixed for a static sensor
  ShadowConfig real_shadow_, virtual_shadow_;
  // Two per thread of the arena (copies of the first), each building a run of segments.
  std::vector<ShadowHullBuilder> builders_;
  std::vector<size_t> run_end_;  // per builder: the end of its run of segments
  Labeller labeller_;
  double focal_;  // pixels per unit of depth across a footprint (the smaller focal length)
  double known_pull_;  // the virtual hulls' pull: the least shift of a virtual near depth by known_hull_slack
  std::vector<size_t> component_;  // a small component's pixels (speck removal, holes)
  std::vector<std::uint8_t> starts_;  // speck removal: pixels that may start a component

  std::vector<float> filtered_a_, filtered_b_, join_t_;
  std::vector<std::uint32_t> kept_flying_;  // rejected flying pixels that kept their reading
  ShadowIntervals real_, virtual_;
  std::vector<float> near_, virtual_near0_, virtual_near_, real_near_;  // before / after dilation
  std::vector<std::int32_t> virtual_links0_, virtual_links_;            // before / after dilation
  std::vector<float> dilation_depth_;
  std::vector<std::int32_t> dilation_links_;
  std::vector<std::uint8_t> mask_, classes_;
  std::vector<std::int32_t> key_, labels_, virtual_labels_;
  // The virtual pass's compact window images, and the window the full images hold data in.
  std::vector<float> win_depth_, win_near0_, win_near_;
  std::vector<std::int32_t> win_links_in_, win_links0_, win_links_;
  ImageWindow placed_;
};

}  // namespace cellwatch
