// Gzipped scenes. The first byte chooses what the rest is: raw bytes of a .gz file (the inflater's
// own errors), or a scene that is compressed here, as one stream or as two members cut at a point
// the second byte chooses, so that mutation works on the scene and not on deflate's bits.
#include <zlib.h>

#include "scene_check.h"

namespace {

std::string gzip(std::string_view bytes) {
  z_stream z{};
  if (deflateInit2(&z, 6, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    epobvh::fuzz::finding("deflateInit2 failed");
  std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  if (deflate(&z, Z_FINISH) != Z_STREAM_END) epobvh::fuzz::finding("deflate failed");
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace epobvh::fuzz;
  if (size < 2) return 0;
  const std::string_view scene = text(data + 2, size - 2);
  const char* names[] = {"input.obj.gz", "input.ply.gz", "input.glb.gz", "input.gltf.gz"};
  const std::string name = names[(data[0] >> 2) % 4];
  std::string file;
  switch (data[0] % 4) {
    case 0:
      file = std::string(scene);
      break;
    case 1:
      file = gzip(scene);
      break;
    default: {
      const std::size_t cut = scene.size() * data[1] / 255;
      file = gzip(scene.substr(0, cut)) + gzip(scene.substr(cut));
      if (data[0] % 4 == 3 && !file.empty()) file.resize(file.size() - 1 - data[1] % 8);
    }
  }
  load_and_check(write_input(file, name));
  return 0;
}
