// The obstacle set's guarantee as a number (issue 13 item 6): every cycle, sample points in the
// unknown true objects (uniform in each part's solid) that lie strictly inside S and count those
// outside every fused object. Noise-free, none may be (README "What is guaranteed"); with noise
// the margins make it statistical, and this measures the rate. A point outside every fused object
// but explained by the known bodies (hidden from every sensor by them, within known_extent:
// Engine::explained) is the documented exception, counted apart.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "engine/engine.h"
#include "sensors/cell_scenario.h"

namespace cellwatch::tools {

class TruePoints {
 public:
  struct Config {
    int points_per_part = 100;  // per part of every unknown object, per cycle
    std::uint64_t seed = 1;     // of the sampling (independent of the simulation's noise)
  };
  // `known`: the engine's known objects (not sampled). Both must outlive this object.
  TruePoints(const CellScenario& cell, std::span<const KnownObject> known, const Config& config);

  // One cycle: the scene at time t against the engine's last cycle (its report r).
  void add(double t, const Engine& engine, const CycleReport& r);
  // Totals, with a one-sided 95 % upper bound on the miss rate (see the .cpp for its assumption).
  void print(std::FILE* out) const;

  long sampled() const { return sampled_; }
  long outside() const { return outside_; }
  long unexplained() const { return unexplained_; }

 private:
  struct Tally {
    long sampled = 0, outside = 0, unexplained = 0;
  };
  const CellScenario& cell_;
  Config config_;
  std::vector<unsigned char> sampled_object_;  // per cell object: unknown
  std::mt19937_64 rng_;
  std::vector<Vec3> points_;
  std::map<std::string, Tally> per_object_;
  struct Miss {  // the first point neither in a fused object nor explained (for a closer look)
    std::string object;
    int part = -1;
    double t = 0;
    Vec3 p{};
    double depth = 0;  // signed distance to the part's surface (< 0: inside)
    bool safe = false;
  } first_;
  long sampled_ = 0, outside_ = 0, unexplained_ = 0, outside_safe_ = 0, unexplained_safe_ = 0;
  int cycles_ = 0, stopped_ = 0, cycles_with_miss_ = 0, safe_cycles_with_miss_ = 0, cycles_unexplained_ = 0,
      safe_cycles_unexplained_ = 0;
};

}  // namespace cellwatch::tools
