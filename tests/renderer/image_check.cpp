// The renderer test's image checks, independent of the renderer: decodes its grayscale PNGs with
// stb_image and prints what run.cmake compares.
//   image_check stats A.png       "mean M variance V" of the linear values (byte / 255)^2
//   image_check diff A.png B.png  "differing D of N" pixels
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb/stb_image.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

namespace {

struct Gray {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;
};

bool load(const char* path, Gray& g) {
  int channels = 0;
  const std::unique_ptr<stbi_uc, void (*)(void*)> data(
      stbi_load(path, &g.width, &g.height, &channels, 1), &stbi_image_free);
  if (!data) {
    std::fprintf(stderr, "%s: %s\n", path, stbi_failure_reason());
    return false;
  }
  g.pixels.assign(data.get(), data.get() + std::size_t(g.width) * g.height);
  return true;
}

// The renderer writes 255 sqrt(value): the value is the square of the byte's fraction.
int stats(const Gray& g) {
  double sum = 0, sum2 = 0;
  for (unsigned char b : g.pixels) {
    const double v = (b / 255.0) * (b / 255.0);
    sum += v;
    sum2 += v * v;
  }
  const double n = double(g.pixels.size()), mean = sum / n;
  std::printf("mean %.6f variance %.6f\n", mean, sum2 / n - mean * mean);
  return 0;
}

int diff(const Gray& a, const Gray& b) {
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "the images differ in size\n");
    return 1;
  }
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) differing += a.pixels[i] != b.pixels[i];
  std::printf("differing %zu of %zu\n", differing, a.pixels.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Gray a, b;
  if (argc == 3 && std::strcmp(argv[1], "stats") == 0) return load(argv[2], a) ? stats(a) : 1;
  if (argc == 4 && std::strcmp(argv[1], "diff") == 0)
    return load(argv[2], a) && load(argv[3], b) ? diff(a, b) : 1;
  std::fprintf(stderr, "usage: image_check stats A.png | diff A.png B.png\n");
  return 2;
}
