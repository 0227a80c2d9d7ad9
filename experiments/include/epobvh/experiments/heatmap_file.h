#pragma once
// Heat maps on disk as NumPy .npy files (float32, shape height x width): the report's Python
// reads them with numpy.load and draws two trees side by side on one colour scale.

#include <string>

#include "epobvh/experiments/measure.h"

namespace epobvh {

// Throws InputError naming the file when it cannot be written.
void write_heatmap_npy(const std::string& path, const Heatmap& heatmap);

}  // namespace epobvh
