// Scalar reference for kernels/mask_morphology.h.
#include "kernels/mask_morphology.h"

namespace cellwatch::reference {

bool morphology_3x3(Morphology op, std::span<const std::uint8_t> mask, const ImageShape& shape,
                    std::vector<std::uint8_t>& scratch, std::vector<std::uint8_t>& out) {
  const int w = shape.width;
  const int h = shape.height;
  return detail::run_morphology(
      op, mask, shape, scratch, out, [&](bool erode, const std::uint8_t* in, std::uint8_t* result) {
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            // Erosion: every in-image window pixel set; dilation: any of them set.
            bool value = erode;
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx;
                const int ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                const bool set = in[static_cast<std::size_t>(ny) * w + nx] != 0;
                value = erode ? (value && set) : (value || set);
              }
            }
            result[static_cast<std::size_t>(y) * w + x] = value ? 1 : 0;
          }
        }
      });
}

}  // namespace cellwatch::reference
