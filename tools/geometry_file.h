// The dump's geometry file (README "The geometry file"): the meshes of a report written with
// --dump, beside it in binary, each distinct vertex or face array stored once. A report line
// refers to an array by its id (its position in the file); a trajectory's zones repeat from cycle
// to cycle (the refitted swept hulls keep their triangles, the lookahead shifts by one sample) and
// static known bodies never change, so most arrays are written once for a whole run.
//
// Layout, little-endian: a 16-byte header — the magic "CWGEOM\0\0", uint32 version (1), uint32 0 —
// then blocks, numbered from 0 in file order: uint32 kind (1: vertices, 2: faces), uint32 count,
// then count x 3 float64 (x, y, z in metres, world frame) or count x 3 uint32 (vertex indices of a
// triangle), zero-padded to a multiple of 8 bytes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "engine/report_json.h"
#include "kernels/vec3.h"

namespace cellwatch::tools {

inline constexpr std::uint32_t kGeometryFileVersion = 1;

// The geometry file of a report: its extension replaced by ".geom" (out/run.jsonl -> out/run.geom).
std::string geometry_path(const std::string& report_path);

class GeometryFileWriter final : public MeshSink {
 public:
  // Creates the file (header only); throws ConfigError when it cannot be written.
  explicit GeometryFileWriter(std::string path);
  // The id of the array: a new block, or the block already holding the same bytes. Throws
  // ConfigError when writing fails.
  long vertices(std::span<const Vec3> v) override;
  long faces(std::span<const std::array<int, 3>> f) override;
  // Pushes what is buffered to the file (a reader may follow the run).
  void flush();
  long blocks() const { return next_id_; }
  const std::string& path() const { return path_; }

 private:
  struct Key {  // two independent 64-bit hashes of kind, count and bytes: equal content, equal key
    std::uint64_t a, b;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return static_cast<std::size_t>(k.a); }
  };
  long store(std::uint32_t kind, std::uint32_t count, const void* data, std::size_t bytes);
  void check();

  std::string path_;
  std::ofstream out_;
  std::unordered_map<Key, long, KeyHash> ids_;
  std::vector<std::uint32_t> indices_;  // faces as written (reused)
  long next_id_ = 0;
};

// Reads a geometry file's block index at construction and each block on demand.
class GeometryFile {
 public:
  // Throws ConfigError naming the file (and the byte offset) when it cannot be read, is not a
  // geometry file, has another version, or a block runs past the end or has an unknown kind.
  explicit GeometryFile(std::string path);
  long blocks() const { return static_cast<long>(blocks_.size()); }
  // The block's array; ConfigError for an id that is not a block of that kind.
  std::vector<Vec3> vertices(long id) const;
  std::vector<std::array<int, 3>> faces(long id) const;
  const std::string& path() const { return path_; }

 private:
  struct Block {
    std::uint32_t kind, count;
    std::uint64_t offset;  // of the payload
  };
  const Block& block(long id, std::uint32_t kind) const;
  void read(const Block& b, void* into, std::size_t bytes) const;

  std::string path_;
  mutable std::ifstream in_;
  std::vector<Block> blocks_;
};

}  // namespace cellwatch::tools
