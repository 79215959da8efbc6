#include "tools/geometry_file.h"

#include <bit>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string_view>
#include <type_traits>

#include "sensors/config_error.h"

namespace cellwatch::tools {

// The file is little-endian and written from memory as it is.
static_assert(std::endian::native == std::endian::little, "the geometry file is written on little-endian machines");
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_standard_layout_v<Vec3>, "a vertex is x, y, z");

namespace {

constexpr char kMagic[8] = {'C', 'W', 'G', 'E', 'O', 'M', '\0', '\0'};
constexpr std::uint32_t kVertices = 1, kFaces = 2;
constexpr std::size_t kHeader = 16, kBlockHeader = 8;

std::size_t padded(std::size_t bytes) { return (bytes + 7) / 8 * 8; }

std::size_t payload_bytes(std::uint32_t kind, std::uint32_t count) {
  return static_cast<std::size_t>(count) * 3 * (kind == kVertices ? sizeof(double) : sizeof(std::uint32_t));
}

// FNV-1a, 64 bits: the second of the two hashes (std::hash is the first).
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

}  // namespace

std::string geometry_path(const std::string& report_path) {
  return std::filesystem::path(report_path).replace_extension(".geom").string();
}

GeometryFileWriter::GeometryFileWriter(std::string path) : path_(std::move(path)), out_(path_, std::ios::binary) {
  if (!out_) throw ConfigError(path_ + ": cannot write the geometry file");
  const std::uint32_t header[2] = {kGeometryFileVersion, 0};
  out_.write(kMagic, sizeof kMagic);
  out_.write(reinterpret_cast<const char*>(header), sizeof header);
  check();
}

long GeometryFileWriter::vertices(std::span<const Vec3> v) {
  return store(kVertices, static_cast<std::uint32_t>(v.size()), v.data(), v.size_bytes());
}

long GeometryFileWriter::faces(std::span<const std::array<int, 3>> f) {
  indices_.clear();
  for (const auto& t : f)
    for (const int i : t) indices_.push_back(static_cast<std::uint32_t>(i));
  return store(kFaces, static_cast<std::uint32_t>(f.size()), indices_.data(), indices_.size() * sizeof(std::uint32_t));
}

long GeometryFileWriter::store(std::uint32_t kind, std::uint32_t count, const void* data, std::size_t bytes) {
  const std::string_view content(static_cast<const char*>(data), bytes);
  // Kind and count in the key: an empty vertex array and an empty face array are not one block.
  const Key key{std::hash<std::string_view>{}(content) ^ (std::uint64_t{kind} << 32 | count), fnv1a(content) ^ kind};
  const auto [it, added] = ids_.try_emplace(key, next_id_);
  if (!added) return it->second;
  const std::uint32_t header[2] = {kind, count};
  out_.write(reinterpret_cast<const char*>(header), sizeof header);
  out_.write(content.data(), static_cast<std::streamsize>(bytes));
  static constexpr char zeros[8] = {};
  out_.write(zeros, static_cast<std::streamsize>(padded(bytes) - bytes));
  check();
  return next_id_++;
}

void GeometryFileWriter::flush() {
  out_.flush();
  check();
}

void GeometryFileWriter::check() {
  if (!out_) throw ConfigError(path_ + ": writing the geometry file failed");
}

GeometryFile::GeometryFile(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) {
  if (!in_) throw ConfigError(path_ + ": cannot read the geometry file");
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  if (ec) throw ConfigError(path_ + ": cannot read the geometry file: " + ec.message());
  char magic[8] = {};
  std::uint32_t header[2] = {};
  in_.read(magic, sizeof magic);
  in_.read(reinterpret_cast<char*>(header), sizeof header);
  if (!in_ || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    throw ConfigError(path_ + ": not a cellwatch geometry file (no CWGEOM header)");
  if (header[0] != kGeometryFileVersion)
    throw ConfigError(path_ + ": geometry file version " + std::to_string(header[0]) + ", this cellwatch reads version " +
                      std::to_string(kGeometryFileVersion));
  std::uint64_t at = kHeader;
  while (at < size) {
    std::uint32_t b[2] = {};
    if (size - at < kBlockHeader || !in_.seekg(static_cast<std::streamoff>(at)) ||
        !in_.read(reinterpret_cast<char*>(b), sizeof b))
      throw ConfigError(path_ + ": truncated block header at byte " + std::to_string(at));
    if (b[0] != kVertices && b[0] != kFaces)
      throw ConfigError(path_ + ": block " + std::to_string(blocks_.size()) + " at byte " + std::to_string(at) +
                        " has the unknown kind " + std::to_string(b[0]));
    const std::uint64_t end = at + kBlockHeader + padded(payload_bytes(b[0], b[1]));
    if (end > size)
      throw ConfigError(path_ + ": block " + std::to_string(blocks_.size()) + " at byte " + std::to_string(at) +
                        " runs past the end of the file (" + std::to_string(size) + " bytes)");
    blocks_.push_back({b[0], b[1], at + kBlockHeader});
    at = end;
  }
}

const GeometryFile::Block& GeometryFile::block(long id, std::uint32_t kind) const {
  if (id < 0 || id >= blocks()) throw ConfigError(path_ + ": no block " + std::to_string(id) + " (the file has " + std::to_string(blocks()) + ")");
  const Block& b = blocks_[static_cast<std::size_t>(id)];
  if (b.kind != kind)
    throw ConfigError(path_ + ": block " + std::to_string(id) + " holds " + (b.kind == kVertices ? "vertices" : "faces") +
                      ", not " + (kind == kVertices ? "vertices" : "faces"));
  return b;
}

void GeometryFile::read(const Block& b, void* into, std::size_t bytes) const {
  in_.clear();
  if (!in_.seekg(static_cast<std::streamoff>(b.offset)) || !in_.read(static_cast<char*>(into), static_cast<std::streamsize>(bytes)))
    throw ConfigError(path_ + ": cannot read the block at byte " + std::to_string(b.offset - kBlockHeader));
}

std::vector<Vec3> GeometryFile::vertices(long id) const {
  const Block& b = block(id, kVertices);
  std::vector<Vec3> v(b.count);
  read(b, v.data(), payload_bytes(b.kind, b.count));
  return v;
}

std::vector<std::array<int, 3>> GeometryFile::faces(long id) const {
  const Block& b = block(id, kFaces);
  std::vector<std::uint32_t> raw(static_cast<std::size_t>(b.count) * 3);
  read(b, raw.data(), payload_bytes(b.kind, b.count));
  std::vector<std::array<int, 3>> f(b.count);
  for (std::size_t t = 0; t < f.size(); ++t)
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t i = raw[3 * t + k];
      // An index beyond int's range is as wrong as any other out-of-range index: the caller checks.
      f[t][k] = i > static_cast<std::uint32_t>(INT32_MAX) ? -1 : static_cast<int>(i);
    }
  return f;
}

}  // namespace cellwatch::tools
