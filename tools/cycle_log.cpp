#include "tools/cycle_log.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/report_json.h"
#include "sensors/config_error.h"
#include "tools/text_format.h"

namespace cellwatch::tools {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x;
  return v.empty() ? NAN : s / static_cast<double>(v.size());
}

}  // namespace

TruthCheck check_against_truth(const GroundTruth& truth, const CycleReport& r, std::vector<GroundTruth::Kind>& kinds,
                               std::vector<ObjectClass>& classes) {
  TruthCheck c;
  truth.classify(r.fused_objects, kinds);
  classify_objects(r, kinds, classes);
  const ObjectCounts counts = count_objects(classes);
  c.pseudo = counts.pseudo;
  c.robot_adjacent = counts.robot_adjacent;
  c.classes = classes;
  c.true_distance = truth.object_distance(r.safety_zones);
  const int n = static_cast<int>(classes.size());
  if (r.collision && r.collision_object >= 0 && r.collision_object < n) c.collision = classes[r.collision_object];
  if (r.closest_object >= 0 && r.closest_object < n) c.closest = classes[r.closest_object];
  return c;
}

CycleLog::CycleLog(Config config)
    : config_(std::move(config)), progress_("cycle", config_.planned ? config_.cycles : 0), causes_(static_cast<size_t>(StopCause::cause_count)) {
  buckets_.resize(static_cast<size_t>(std::clamp(config_.cycles / 15, 1, 12)));
  if (config_.robot)
    for (int l = 0; l < config_.robot->link_count(); ++l) link_names_.push_back(config_.robot->link(l).name);
  if (!config_.report.empty()) {
    report_.open(config_.report);
    if (!report_) throw ConfigError(config_.report + ": cannot write the report");
    if (config_.dump) {
      geometry_ = std::make_unique<GeometryFileWriter>(geometry_path(config_.report));
      geometry_name_ = std::filesystem::path(geometry_->path()).filename().string();
    }
  }
}

void CycleLog::add(const CycleReport& r, long frame, double t, double input_ms, double engine_ms, const TruthCheck& truth) {
  // A cycle without a check (no truth for its frame) counts for nothing against ground truth.
  const bool gt = config_.ground_truth && truth.pseudo >= 0;
  progress_.update(added_ + 1);
  input_ms_.push_back(input_ms);
  engine_ms_.push_back(engine_ms);
  for (const StageTimes::Step& step : StageTimes::steps) stage_sum_.*step.ms += r.stage_ms.*step.ms;
  const int pseudo = gt ? truth.pseudo : -1;
  if (gt) {
    pseudo_counts_.push_back(pseudo);
    adjacent_counts_.push_back(truth.robot_adjacent);
    cycles_with_pseudo_ += pseudo > 0;
    // The reported distance must never exceed the true one (noise aside: margins are statistical).
    if (r.safe && std::isfinite(r.min_distance) && r.min_distance > truth.true_distance + 1e-6) ++unsound_;
  }
  clip_counts_.push_back(r.fusion_clips);
  work_counts_.push_back(r.work_spent);
  fallback_groups_ += r.fallbacks.groups;
  fallback_tests_ += r.fallbacks.tests;
  fallback_pairs_ += r.fallbacks.pairs;
  fallback_cycles_ += r.fallbacks.groups + r.fallbacks.tests + r.fallbacks.pairs > 0;
  covers_ += r.fusion_covers;
  cover_cycles_ += r.fusion_covers > 0;
  known_cover_cycles_ += r.fusion_known_covers > 0;
  voxel_misses_ += r.voxel_misses;
  grouped_ += r.fusion_grouped;
  voxel_pruned_ += r.fusion_voxel_pruned;
  voxels_marked_ += static_cast<double>(r.voxels_marked);
  const char* stop_cause = nullptr;
  if (r.safe) {
    ++safe_;
    if (std::isfinite(r.min_distance)) distances_.push_back(r.min_distance);
  } else {
    ++unsafe_reasons_[to_string(r.reason)];
    StopExplanation why = explain_stop(r, config_.sensors, gt ? truth.collision : std::nullopt, link_names_);
    stop_cause = to_key(why.cause);
    CauseTally& tally = causes_[static_cast<size_t>(why.cause)];
    if (tally.cycles++ == 0) {
      tally.first_frame = frame;
      tally.first = std::move(why);
    }
  }
  if (r.collision) {
    ++collisions_;
    if (first_collision_ < 0) {
      first_collision_ = frame;
      first_collision_time_ = t;
      first_collision_text_ = r.reason_text;
    }
  }
  fused_counts_.push_back(r.fused);
  robot_piece_counts_.push_back(r.robot_pieces);
  scale_sum_ += r.velocity_scale;
  const int bucket_count = static_cast<int>(buckets_.size());
  Bucket& b = buckets_[static_cast<size_t>(std::min(bucket_count - 1, added_ * bucket_count / std::max(config_.cycles, 1)))];
  if (b.cycles == 0) b.t0 = t;
  b.t1 = t;
  ++b.cycles;
  b.collisions += r.collision;
  b.unsafe += !r.safe;
  b.pseudo += std::max(pseudo, 0);
  b.scale += r.velocity_scale;
  if (r.safe) b.min_distance = std::min(b.min_distance, r.min_distance);
  if (!r.safe) b.min_distance = std::min(b.min_distance, 0.0);
  ++added_;

  if (report_.is_open()) {
    const ReportExtra extra[] = {{"pseudo_objects", gt ? static_cast<double>(pseudo) : NAN},
                                 {"robot_adjacent", gt ? static_cast<double>(truth.robot_adjacent) : NAN},
                                 {"true_distance", gt ? truth.true_distance : NAN}};
    class_names_.clear();
    for (const ObjectClass c : truth.classes) class_names_.push_back(to_string(c));
    const auto name = [](const std::optional<ObjectClass>& c) { return c ? to_string(*c) : nullptr; };
    const ReportTruth report_truth{name(truth.collision), name(truth.closest), class_names_};
    ReportLabel labels[2] = {};
    int label_count = 0;
    if (stop_cause) labels[label_count++] = {"stop_cause", stop_cause};
    if (geometry_ && !cell_written_) labels[label_count++] = {"geometry", geometry_name_.c_str()};
    CycleReport untimed;
    if (!config_.timing) {  // wall-clock times are the only thing that differs between equal runs
      untimed = r;
      untimed.stage_ms = {};
    }
    report_ << to_json_line(config_.timing ? r : untimed, config_.dump,
                            config_.ground_truth ? std::span<const ReportExtra>(extra) : std::span<const ReportExtra>(),
                            gt ? &report_truth : nullptr,
                            std::span<const ReportLabel>(labels, static_cast<size_t>(label_count)),
                            cell_written_ ? nullptr : config_.engine, geometry_.get())
            << '\n';
    cell_written_ = true;
    // The blocks a line refers to reach the file no later than the line (a reader may follow).
    if (geometry_) geometry_->flush();
  }
}

void CycleLog::print_report_file(std::FILE* out) {
  if (!report_.is_open()) return;
  report_.flush();
  std::fprintf(out, "\nreport: %s (%d lines", config_.report.c_str(), added_);
  if (geometry_) {
    geometry_->flush();
    std::error_code ec;
    const auto report_bytes = std::filesystem::file_size(config_.report, ec);
    const auto geometry_bytes = std::filesystem::file_size(geometry_->path(), ec);
    if (!ec && added_ > 0)
      std::fprintf(out, ", with geometry in %s: %ld arrays; %.1f kB per cycle with the report", geometry_->path().c_str(),
                   geometry_->blocks(), static_cast<double>(report_bytes + geometry_bytes) / added_ / 1000);
  }
  std::fprintf(out, ")\n");
}

void CycleLog::print_summary(double wall_s, std::FILE* out) {
  progress_.finish();
  const int frames = added_;
  const double engine_total_s = mean(engine_ms_) * frames / 1000;
  std::fprintf(out,
               "\ncycles       %d in %.1f s wall; engine %.2f ms per cycle (median %.2f, p99 %.2f, max %.2f) = %.0f "
               "cycles/s; %s %.2f ms per frame\n",
               frames, wall_s, mean(engine_ms_), quantile(engine_ms_, 0.5), quantile(engine_ms_, 0.99),
               quantile(engine_ms_, 1.0), frames / std::max(engine_total_s, 1e-9), config_.input, mean(input_ms_));
  std::fprintf(out, "stages       mean ms:");
  for (const StageTimes::Step& step : StageTimes::steps)
    std::fprintf(out, "%s %s %.2f", &step == StageTimes::steps ? "" : ",", step.name, stage_sum_.*step.ms / std::max(frames, 1));
  std::fprintf(out, "\n");
  std::fprintf(out, "safe         %d of %d cycles (%.1f %%)", safe_, frames, 100.0 * safe_ / std::max(frames, 1));
  for (const auto& [why, count] : unsafe_reasons_) std::fprintf(out, "; %s %d", why.c_str(), count);
  std::fprintf(out, "\n");
  if (first_collision_ >= 0)
    std::fprintf(out, "collisions   %d cycles; first at frame %ld (t = %.2f s): %s\n", collisions_, first_collision_,
                 first_collision_time_, first_collision_text_.c_str());
  else
    std::fprintf(out, "collisions   none\n");
  if (safe_ < frames) {
    // Stops grouped by cause, most frequent first, with the first stop of each explained.
    std::vector<int> order;
    for (int c = 0; c < static_cast<int>(causes_.size()); ++c)
      if (causes_[c].cycles > 0) order.push_back(c);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return causes_[x].cycles > causes_[y].cycles; });
    const CauseTally& main_cause = causes_[order.front()];
    std::fprintf(out, "main cause   %s: %s of %s unsafe cycles (%s)\n", to_string(static_cast<StopCause>(order.front())),
                 count_text(main_cause.cycles).c_str(), count_text(frames - safe_).c_str(),
                 percent_text(main_cause.cycles, frames - safe_).c_str());
    std::fprintf(out, "stops by cause:\n");
    for (const int c : order) {
      const CauseTally& t = causes_[c];
      std::fprintf(out, "  %6s  %s; first at frame %ld: %s\n          fix: %s\n", count_text(t.cycles).c_str(),
                   to_string(static_cast<StopCause>(c)), t.first_frame, t.first.text.c_str(), t.first.fix.c_str());
    }
  }
  if (!distances_.empty())
    std::fprintf(out, "min distance safe cycles: min %.3f m, 10%% %.3f m, median %.3f m, max %.3f m\n",
                 quantile(distances_, 0.0), quantile(distances_, 0.1), quantile(distances_, 0.5),
                 quantile(distances_, 1.0));
  std::fprintf(out, "speed        mean velocity scale %.2f\n", scale_sum_ / std::max(frames, 1));
  std::fprintf(out,
               "obstacles    per cycle: %.1f fused objects (obstacles, pseudo-objects included), after %.1f robot "
               "pieces explained by the known volumes were dropped\n",
               mean(fused_counts_), mean(robot_piece_counts_));
  std::fprintf(out,
               "fusion       clips per cycle: mean %.0f, p99 %.0f, max %.0f (budget %d); covers (bounded-work "
               "fallback) %ld in %d cycles, all-known in %d; %.1f pieces per cycle merged into fragment groups\n",
               mean(clip_counts_), quantile(clip_counts_, 0.99), quantile(clip_counts_, 1.0), config_.max_clips, covers_,
               cover_cycles_, known_cover_cycles_, grouped_ / std::max(frames, 1));
  std::fprintf(out,
               "budget       operations per cycle (fusion, groups, known-space tests, distances): mean %.0f, p99 %.0f, "
               "max %.0f (max_clips %d); fallbacks after fusion in %d cycles: %ld groups not formed, %ld objects "
               "untested, %ld distance pairs at their lower bound\n",
               mean(work_counts_), quantile(work_counts_, 0.99), quantile(work_counts_, 1.0), config_.max_clips,
               fallback_cycles_, fallback_groups_, fallback_tests_, fallback_pairs_);
  if (config_.voxel_size > 0)
    std::fprintf(out,
                 "voxels       %.0f marked by every sensor per cycle (%.3g m); %.1f partial tuples pruned per cycle; "
                 "self-check: %ld fused objects with a vertex outside them\n",
                 voxels_marked_ / std::max(frames, 1), config_.voxel_size, voxel_pruned_ / std::max(frames, 1),
                 voxel_misses_);
  if (config_.ground_truth) {
    const int checked = static_cast<int>(pseudo_counts_.size());
    std::fprintf(out, "pseudo       %.2f pseudo-objects per cycle (no true object inside), in %d of %d cycles (%.1f %%)",
                 mean(pseudo_counts_), cycles_with_pseudo_, checked, 100.0 * cycles_with_pseudo_ / std::max(checked, 1));
    if (checked < frames) std::fprintf(out, "; %d cycles without ground truth", frames - checked);
    std::fprintf(out, "\n");
    std::fprintf(out, "leftovers    %.2f robot-adjacent leftovers per cycle (obstacles holding only the robot)\n",
                 mean(adjacent_counts_));
    std::fprintf(out, "soundness    %d safe cycles reported a distance above the true one\n", unsound_);
  }
  std::fprintf(out, "\n  time span        min distance  speed  unsafe  collisions  pseudo-objects\n");
  for (const Bucket& b : buckets_) {
    if (b.cycles == 0) continue;
    std::fprintf(out, "  %6.1f-%6.1f s  %10s    %4.2f  %6d  %10d  %14d\n", b.t0, b.t1,
                 metres_text(b.min_distance).c_str(),
                 b.scale / b.cycles, b.unsafe, b.collisions, b.pseudo);
  }
}

}  // namespace cellwatch::tools
