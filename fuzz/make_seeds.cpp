// make_seeds DIR: writes the seed corpus of every fuzz target into DIR/TARGET/.
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "seeds.h"

namespace {

using epobvh::fuzz::Corpus;

std::string gzip(const std::string& bytes) {
  uLongf n = compressBound(uLong(bytes.size())) + 32;
  std::string out(n, '\0');
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY);
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
  z.avail_in = uInt(bytes.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

void write(const std::filesystem::path& dir, const Corpus& corpus) {
  std::filesystem::create_directories(dir);
  for (const auto& [name, bytes] : corpus) {
    std::ofstream out(dir / name, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds DIR\n");
    return 2;
  }
  using namespace epobvh::fuzz;
  const std::filesystem::path dir = argv[1];
  write(dir / "obj", obj_seeds());
  write(dir / "ply", ply_seeds());
  write(dir / "gltf", gltf_seeds());
  Corpus gz = gzip_seeds();
  // The raw mode: a real gzip file, so that mutation starts inside a valid stream.
  gz["raw_obj"] = std::string("\x00\x00", 2) + gzip(obj_seeds().at("corners.obj"));
  write(dir / "gzip", gz);
  for (const char* t : {"bvh", "rays"}) write(dir / t, binary_seeds(t));
  for (const char* t : {"config", "ray_spec", "camera", "builtin"})
    write(dir / t, text_seeds(t, EPOBVH_SOURCE_DIR));
  return 0;
}
