// glTF 2.0 (.gltf with embedded or external buffers, .glb) through assimp, which handles the JSON,
// base64 buffers, accessors and sparse data. The node graph is flattened here, in double
// precision, so that every instance of a mesh lands in world space.

#include <assimp/BaseImporter.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <array>
#include <assimp/Importer.hpp>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "loaders.h"

namespace epobvh::detail {
namespace {

using Matrix = std::array<std::array<double, 4>, 4>;

Matrix to_double(const aiMatrix4x4& m) {
  Matrix r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = m[i][j];
  return r;
}

Matrix multiply(const Matrix& a, const Matrix& b) {
  Matrix r{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) r[i][j] += a[i][k] * b[k][j];
  return r;
}

// assimp matrices are row-major with the translation in the last column.
Vec3f transform(const Matrix& m, const aiVector3D& p) {
  double out[3];
  for (int i = 0; i < 3; ++i) out[i] = m[i][0] * p.x + m[i][1] * p.y + m[i][2] * p.z + m[i][3];
  return {float(out[0]), float(out[1]), float(out[2])};
}

class Flattener {
 public:
  Flattener(const SourceFile& src, const aiScene& scene, TriangleCollector& out)
      : src_(src), scene_(scene), out_(out) {}

  // Depth first, children in file order: the triangle order is the same on every run.
  void run() {
    std::vector<std::pair<const aiNode*, Matrix>> stack;
    stack.emplace_back(scene_.mRootNode, to_double(scene_.mRootNode->mTransformation));
    while (!stack.empty()) {
      const auto [node, world] = stack.back();
      stack.pop_back();
      for (unsigned i = 0; i < node->mNumMeshes; ++i) mesh(*node, world, node->mMeshes[i]);
      for (unsigned i = node->mNumChildren; i-- > 0;) {
        const aiNode* child = node->mChildren[i];
        stack.emplace_back(child, multiply(world, to_double(child->mTransformation)));
      }
    }
    if (skipped_ > 0)
      out_.warn(fmt::format("{}: {} point or line primitive(s) ignored", src_.path, skipped_));
  }

 private:
  void mesh(const aiNode& node, const Matrix& world, unsigned index) {
    if (index >= scene_.mNumMeshes)
      src_.fail(fmt::format("node '{}' refers to a missing mesh", node.mName.C_Str()));
    const aiMesh& m = *scene_.mMeshes[index];
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) {
        ++skipped_;
        continue;
      }
      Vec3f p[3];
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m.mNumVertices)
          src_.fail(
              fmt::format("mesh '{}' triangle {}: vertex index {} is out of range ({} "
                          "vertices)",
                          m.mName.C_Str(), f, face.mIndices[k], m.mNumVertices));
        p[k] = transform(world, m.mVertices[face.mIndices[k]]);
      }
      out_.add(Triangle{p[0], p[1], p[2]}, [&] {
        return fmt::format("mesh '{}' triangle {} in node '{}'", m.mName.C_Str(), f,
                           node.mName.C_Str());
      });
    }
  }

  const SourceFile& src_;
  const aiScene& scene_;
  TriangleCollector& out_;
  std::uint64_t skipped_ = 0;
};

std::uint32_t le32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | std::uint8_t(b[at + std::size_t(k)]);
  return v;
}

// The GLB container (glTF 2.0 spec, "Binary glTF Layout"): the 12-byte header's length must be
// the file's, and the chunks must tile the rest. assimp trusts the header's length, so a wrong
// one is caught here, naming the byte.
void check_glb_container(const SourceFile& src) {
  const std::string& b = src.bytes;
  const std::string no = "cannot read it as glTF: ";
  if (b.size() < 12)
    src.fail_byte(0, no + fmt::format("a GLB file starts with a 12-byte header, the file has {} "
                                      "bytes",
                                      b.size()));
  if (le32(b, 4) != 2)
    src.fail_byte(4, no + fmt::format("GLB version {} (only 2 is read)", le32(b, 4)));
  if (le32(b, 8) != b.size())
    src.fail_byte(8, no + fmt::format("the GLB header gives a length of {} bytes, the file has {}",
                                      le32(b, 8), b.size()));
  for (std::size_t at = 12; at < b.size();) {
    if (b.size() - at < 8) src.fail_byte(at, no + "the file ends inside a GLB chunk header");
    const std::uint64_t length = le32(b, at);
    if (length > b.size() - at - 8)
      src.fail_byte(at, no + fmt::format("a GLB chunk of {} bytes runs past the end of the file "
                                         "({} bytes left)",
                                         length, b.size() - at - 8));
    at += 8 + length;
  }
}

// assimp falls back to every format it knows when its glTF importers refuse a file: an OBJ named
// .glb was read by assimp's OBJ importer, which crashed on a damaged one read from memory. Only
// the glTF importers stay registered.
void keep_only_gltf_importers(const SourceFile& src, Assimp::Importer& importer) {
  for (std::size_t i = importer.GetImporterCount(); i-- > 0;) {
    const aiImporterDesc* info = importer.GetImporterInfo(i);
    const std::string_view ext = info && info->mFileExtensions ? info->mFileExtensions : "";
    if (ext.find("gltf") != std::string_view::npos || ext.find("glb") != std::string_view::npos)
      continue;
    Assimp::BaseImporter* other = importer.GetImporter(i);
    importer.UnregisterLoader(other);
    delete other;  // an unregistered importer is no longer the Importer's to delete
  }
  if (importer.GetImporterCount() == 0) src.fail("this assimp has no glTF importer");
}

}  // namespace

void load_gltf(const SourceFile& src, TriangleCollector& out) {
  if (src.bytes.starts_with("glTF")) check_glb_container(src);
  Assimp::Importer importer;
  keep_only_gltf_importers(src, importer);
  const unsigned flags = aiProcess_Triangulate | aiProcess_ValidateDataStructure;
  // From memory only when we had to decompress: then external buffers cannot be found, which the
  // docs say; a plain file is read by path so that its .bin and other URIs resolve.
  const aiScene* scene =
      src.gzipped ? importer.ReadFileFromMemory(src.bytes.data(), src.bytes.size(), flags,
                                                format_extension(src.path).c_str())
                  : importer.ReadFile(src.path, flags);
  if (!scene || !scene->mRootNode)
    src.fail(fmt::format("cannot read it as glTF: {}", importer.GetErrorString()));
  Flattener(src, *scene, out).run();
}

}  // namespace epobvh::detail
