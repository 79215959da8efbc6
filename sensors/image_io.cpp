#include "sensors/image_io.h"

#include <png.h>

#include <bit>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "sensors/config_error.h"
#include "sensors/sensor_limits.h"

namespace cellwatch {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw ConfigError(path + ": " + what); }

// ---- libpng, classic API. setjmp/longjmp error handling: the functions that call setjmp keep only
// trivially destructible locals, so a longjmp never skips a destructor. ----

struct PngError {
  char message[256] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* e = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(e->message, sizeof e->message, "%s", msg);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

constexpr bool kLittleEndian = std::endian::native == std::endian::little;

// Writes `height` rows of `row_bytes` each (16-bit samples in host byte order). Returns "" or the
// error.
std::string write_png_rows(const char* path, int width, int height, int bit_depth, int color_type,
                           const unsigned char* data, size_t row_bytes) {
  FILE* f = std::fopen(path, "wb");
  if (!f) return std::string("cannot write file: ") + std::strerror(errno);
  PngError err;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, on_png_error, on_png_warning);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return "libpng: out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return std::string("libpng: ") + err.message;
  }
  png_init_io(png, f);
  png_set_compression_level(png, 3);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth, color_type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16 && kLittleEndian) png_set_swap(png);
  for (int y = 0; y < height; ++y) png_write_row(png, data + static_cast<size_t>(y) * row_bytes);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fclose(f) != 0) return std::string("cannot write file: ") + std::strerror(errno);
  return "";
}

struct PngReader {
  FILE* f = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngError err;
  int width = 0, height = 0, bit_depth = 0, color_type = 0;

  ~PngReader() {
    if (png) png_destroy_read_struct(&png, &info, nullptr);
    if (f) std::fclose(f);
  }
};

std::string read_png_header(PngReader& r, const char* path) {
  r.f = std::fopen(path, "rb");
  if (!r.f) return std::string("cannot open file: ") + std::strerror(errno);
  unsigned char sig[8];
  if (std::fread(sig, 1, 8, r.f) != 8 || png_sig_cmp(sig, 0, 8) != 0) return "not a PNG file";
  r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.err, on_png_error, on_png_warning);
  if (!r.png) return "libpng: out of memory";
  r.info = png_create_info_struct(r.png);
  if (!r.info) return "libpng: out of memory";
  if (setjmp(png_jmpbuf(r.png))) return std::string("libpng: ") + r.err.message;
  png_init_io(r.png, r.f);
  png_set_sig_bytes(r.png, 8);
  png_read_info(r.png, r.info);
  r.width = static_cast<int>(png_get_image_width(r.png, r.info));
  r.height = static_cast<int>(png_get_image_height(r.png, r.info));
  r.bit_depth = png_get_bit_depth(r.png, r.info);
  r.color_type = png_get_color_type(r.png, r.info);
  if (r.bit_depth == 16 && kLittleEndian) png_set_swap(r.png);
  return "";
}

std::string read_png_rows(PngReader& r, unsigned char* data, size_t row_bytes) {
  if (setjmp(png_jmpbuf(r.png))) return std::string("libpng: ") + r.err.message;
  if (png_get_interlace_type(r.png, r.info) != PNG_INTERLACE_NONE) return "interlaced PNG not supported";
  for (int y = 0; y < r.height; ++y) png_read_row(r.png, data + static_cast<size_t>(y) * row_bytes, nullptr);
  png_read_end(r.png, nullptr);
  return "";
}

void write_gray16(const std::string& path, int width, int height, const std::vector<uint16_t>& values) {
  if (width < 1 || height < 1) fail(path, "cannot write an empty image");
  const std::string e =
      write_png_rows(path.c_str(), width, height, 16, PNG_COLOR_TYPE_GRAY,
                     reinterpret_cast<const unsigned char*>(values.data()), static_cast<size_t>(width) * 2);
  if (!e.empty()) fail(path, e);
}

// Reads a 16-bit greyscale PNG into values (resized to width * height).
void read_gray16(const std::string& path, int& width, int& height, std::vector<uint16_t>& values) {
  PngReader r;
  std::string e = read_png_header(r, path.c_str());
  if (!e.empty()) fail(path, e);
  if (r.bit_depth != 16 || r.color_type != PNG_COLOR_TYPE_GRAY)
    fail(path, "expected a 16-bit greyscale PNG, got bit depth " + std::to_string(r.bit_depth) + ", colour type " +
                   std::to_string(r.color_type));
  // The header's size is checked before anything is allocated for it (libpng allows 10^6 x 10^6).
  e = sensor_pixels_error(r.width, r.height);
  if (!e.empty()) fail(path, e);
  width = r.width;
  height = r.height;
  values.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
  e = read_png_rows(r, reinterpret_cast<unsigned char*>(values.data()), static_cast<size_t>(width) * 2);
  if (!e.empty()) fail(path, e);
}

// Scratch for conversions (per thread: file I/O is not on the per-cycle path, but frame-set
// readers may run on several threads).
std::vector<uint16_t>& scratch16() {
  thread_local std::vector<uint16_t> s;
  return s;
}

}  // namespace

uint16_t depth_millimetres(float depth) {
  const double d = depth;
  const long v = (d >= 0 && d < 1e6) ? std::lround(d * 1000) : 0;  // NaN, negative, huge: invalid
  return v <= 65535 ? static_cast<uint16_t>(v) : 0;
}

float depth_metres(uint16_t millimetres) {
  return millimetres == 0 ? kInvalidDepth : static_cast<float>(millimetres * 0.001);
}

void write_depth_png(const std::string& path, const DepthImage& depth) {
  std::vector<uint16_t>& mm = scratch16();
  mm.resize(depth.size());
  for (size_t i = 0; i < depth.size(); ++i) mm[i] = depth_millimetres(depth.pixels[i]);
  write_gray16(path, depth.width, depth.height, mm);
}

void read_depth_png(const std::string& path, DepthImage& depth) {
  std::vector<uint16_t>& mm = scratch16();
  int w = 0, h = 0;
  read_gray16(path, w, h, mm);
  depth.resize(w, h, kInvalidDepth);
  for (size_t i = 0; i < mm.size(); ++i) depth.pixels[i] = depth_metres(mm[i]);
}

DepthImage read_depth_png(const std::string& path) {
  DepthImage d;
  read_depth_png(path, d);
  return d;
}

void write_id_png(const std::string& path, const IdImage& ids) {
  std::vector<uint16_t>& v = scratch16();
  v.resize(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    const int32_t id = ids.pixels[i];
    v[i] = (id >= -1 && id <= 65534) ? static_cast<uint16_t>(id + 1) : 0xFFFF;
  }
  write_gray16(path, ids.width, ids.height, v);
}

void read_id_png(const std::string& path, IdImage& ids) {
  std::vector<uint16_t>& v = scratch16();
  int w = 0, h = 0;
  read_gray16(path, w, h, v);
  ids.resize(w, h, kNoId);
  for (size_t i = 0; i < v.size(); ++i) ids.pixels[i] = static_cast<int32_t>(v[i]) - 1;
}

void write_rgb_png(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width < 1 || height < 1) fail(path, "cannot write an empty image");
  if (rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    fail(path, "RGB buffer size does not match " + std::to_string(width) + " x " + std::to_string(height));
  const std::string e =
      write_png_rows(path.c_str(), width, height, 8, PNG_COLOR_TYPE_RGB, rgb.data(), static_cast<size_t>(width) * 3);
  if (!e.empty()) fail(path, e);
}

void read_rgb_png(const std::string& path, int& width, int& height, std::vector<uint8_t>& rgb) {
  PngReader r;
  std::string e = read_png_header(r, path.c_str());
  if (!e.empty()) fail(path, e);
  if (r.bit_depth != 8 || r.color_type != PNG_COLOR_TYPE_RGB)
    fail(path, "expected an 8-bit RGB PNG, got bit depth " + std::to_string(r.bit_depth) + ", colour type " +
                   std::to_string(r.color_type));
  width = r.width;
  height = r.height;
  rgb.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 3);
  e = read_png_rows(r, rgb.data(), static_cast<size_t>(width) * 3);
  if (!e.empty()) fail(path, e);
}

// ---- NumPy .npy (format version 1.0) ----

void write_depth_npy(const std::string& path, const DepthImage& depth) {
  static_assert(kLittleEndian, "npy writer assumes a little-endian host");
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(depth.height) + ", " +
                       std::to_string(depth.width) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n', padded to a multiple of 64 bytes.
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  if (!out) fail(path, std::string("cannot write file: ") + std::strerror(errno));
  const unsigned char preamble[8] = {0x93, 'N', 'U', 'M', 'P', 'Y', 1, 0};
  out.write(reinterpret_cast<const char*>(preamble), 8);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.write(reinterpret_cast<const char*>(&len), 2);
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  out.write(reinterpret_cast<const char*>(depth.pixels.data()), static_cast<std::streamsize>(depth.size() * 4));
  if (!out) fail(path, "write failed");
}

void read_depth_npy(const std::string& path, DepthImage& depth) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open file: ") + std::strerror(errno));
  unsigned char preamble[10];
  if (!in.read(reinterpret_cast<char*>(preamble), 10) || std::memcmp(preamble, "\x93NUMPY", 6) != 0 || preamble[6] != 1)
    fail(path, "not a version 1 .npy file");
  const size_t len = preamble[8] | (static_cast<size_t>(preamble[9]) << 8);
  std::string header(len, '\0');
  if (!in.read(header.data(), static_cast<std::streamsize>(len))) fail(path, "truncated .npy header");
  if (header.find("'descr': '<f4'") == std::string::npos) fail(path, "expected float32 ('<f4') data, header " + header);
  if (header.find("'fortran_order': False") == std::string::npos) fail(path, "expected C-order data");
  const size_t s = header.find("'shape': (");
  int h = 0, w = 0;
  if (s == std::string::npos || std::sscanf(header.c_str() + s, "'shape': (%d, %d)", &h, &w) != 2 || h < 1 || w < 1)
    fail(path, "expected a 2-dimensional shape, header " + header);
  // The data must be all there before anything is allocated for it: a damaged header is an error,
  // not an allocation of its claimed size.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff data_bytes = in.tellg() - data_start;
  in.seekg(data_start);
  if (data_bytes < 0 || static_cast<unsigned long long>(data_bytes) / 4 / static_cast<unsigned long long>(w) <
                            static_cast<unsigned long long>(h))
    fail(path, "truncated .npy data");
  depth.resize(w, h, kInvalidDepth);
  if (!in.read(reinterpret_cast<char*>(depth.pixels.data()), static_cast<std::streamsize>(depth.size() * 4)))
    fail(path, "truncated .npy data");
}

}  // namespace cellwatch
