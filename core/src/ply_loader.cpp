// PLY: ascii, binary_little_endian and binary_big_endian; positions from element 'vertex',
// triangles from element 'face' (polygons, fan-triangulated) and 'tristrips' (-1 restarts); any
// other element and property is skipped.
//
// Hand-written rather than through assimp (or a PLY library) for two reasons: the 7.7M-triangle
// sanmiguel_partial.ply.gz must load in about a second from memory we already decompressed, and a
// malformed file must be reported with the byte offset (binary) or line (ascii) of the problem.

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "epobvh/core/error.h"
#include "loaders.h"
#include "ply_header.h"
#include "ply_values.h"

namespace epobvh::detail {
namespace {

struct PlyTriangle {
  std::uint32_t v[3];
  std::uint32_t record;  // of its face or strip, for the degenerate warnings
};

// Triangles that one element produced before the vertices were read, so that warnings can name
// the element.
struct TriangleRun {
  const PlyElement* element;
  std::size_t begin, end;
};

enum class Role { vertex, face, strips, skip };

struct ElementPlan {
  Role role = Role::skip;
  int xyz[3] = {-1, -1, -1};  // vertex: the positions' property indices
  int indices = -1;           // face, strips: the index list
};

// Triangles go straight to the collector when the vertices came first (the usual layout);
// otherwise they wait as index triples until the vertices have been read, in file order.
class PlyReader {
 public:
  PlyReader(const SourceFile& src, const PlyHeader& header, TriangleCollector& out)
      : src_(src), header_(header), out_(out) {
    plan();
  }

  template <typename Values>
  void read(Values& in) {
    for (const PlyElement& e : header_.elements) {
      const ElementPlan& p = plans_[&e - header_.elements.data()];
      in.context.element = &e;
      const std::size_t first = deferred_.size();
      const std::size_t bounded = std::min<std::size_t>(e.count, max_records());
      direct_ = vertices_read_ && runs_.empty();
      if (p.role == Role::vertex) positions_.reserve(bounded);
      if (p.role == Role::face && direct_) out_.reserve(out_.size() + bounded);
      if (p.role == Role::face && !direct_) deferred_.reserve(deferred_.size() + bounded);
      for (std::uint64_t r = 0; r < e.count; ++r) {
        in.context.record = r;
        record(in, e, p);
      }
      if (p.role == Role::vertex) vertices_read_ = true;
      if ((p.role == Role::face || p.role == Role::strips) && !direct_)
        runs_.push_back({&e, first, deferred_.size()});
    }
  }

  void emit_deferred() const {
    for (const TriangleRun& run : runs_)
      for (std::size_t i = run.begin; i < run.end; ++i) {
        const PlyTriangle& t = deferred_[i];
        emit(t.v[0], t.v[1], t.v[2], *run.element, t.record);
      }
  }

 private:
  void emit(std::uint32_t a, std::uint32_t b, std::uint32_t c, const PlyElement& e,
            std::uint32_t record) const {
    out_.add(Triangle{positions_[a], positions_[b], positions_[c]},
             [&] { return fmt::format("{} {} (0-based)", e.name, record); });
  }

  void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c, const PlyElement& e,
                std::uint32_t record) {
    if (direct_) {
      emit(a, b, c, e, record);
    } else {
      deferred_.push_back({{a, b, c}, record});
    }
  }

  // A bound on any element's record count that a file of this size can hold (records of a useful
  // element take at least one byte), so that a lying header cannot make us reserve terabytes.
  std::size_t max_records() const { return src_.bytes.size(); }

  void plan() {
    bool has_triangles = false;
    for (const PlyElement& e : header_.elements) {
      ElementPlan p;
      if (e.name == "vertex") {
        p.role = Role::vertex;
        vertex_count_ = e.count;
        for (int k = 0; k < 3; ++k) {
          const char* axis[] = {"x", "y", "z"};
          p.xyz[k] = e.find(axis[k]);
          if (p.xyz[k] < 0 || e.properties[p.xyz[k]].is_list)
            src_.fail_line(e.line,
                           fmt::format("element 'vertex' has no scalar property '{}'", axis[k]));
        }
        if (e.count > std::numeric_limits<std::uint32_t>::max())
          src_.fail_line(e.line, "more than 2^32-1 vertices are not supported");
      } else if (e.name == "face" || e.name == "tristrips") {
        p.role = e.name == "face" ? Role::face : Role::strips;
        p.indices = e.find("vertex_indices");
        if (p.indices < 0 && p.role == Role::face) p.indices = e.find("vertex_index");
        if (p.indices < 0 || !e.properties[p.indices].is_list)
          src_.fail_line(e.line, fmt::format("element '{}' has no list property "
                                             "'vertex_indices'",
                                             e.name));
        if (!ply_type_is_integer(e.properties[p.indices].type))
          src_.fail_line(e.line, "vertex indices must have an integer type");
        if (e.count > std::numeric_limits<std::uint32_t>::max())
          src_.fail_line(e.line,
                         fmt::format("more than 2^32-1 {} records are not supported", e.name));
        has_triangles = true;
      }
      plans_.push_back(p);
    }
    if (!has_triangles)
      src_.fail_line(header_.header_lines,
                     "the header declares no 'face' or 'tristrips' element: no triangles");
    if (plans_.end() == std::find_if(plans_.begin(), plans_.end(),
                                     [](const ElementPlan& p) { return p.role == Role::vertex; }))
      src_.fail_line(header_.header_lines, "the header declares no 'vertex' element");
  }

  template <typename Values>
  void record(Values& in, const PlyElement& e, const ElementPlan& p) {
    Vec3f pos;
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const PlyProperty& prop = e.properties[i];
      in.context.property = &prop;
      if (!prop.is_list) {
        if (p.role != Role::vertex) {
          in.skip(prop.type);
          continue;
        }
        const int axis = int(i) == p.xyz[0]   ? 0
                         : int(i) == p.xyz[1] ? 1
                         : int(i) == p.xyz[2] ? 2
                                              : -1;
        if (axis < 0) {
          in.skip(prop.type);
        } else {
          pos[axis] = static_cast<float>(in.real(prop.type));
        }
        continue;
      }
      const std::int64_t n = in.integer(prop.count_type);
      if (n < 0) in.fail_last(fmt::format("negative list length {}", n));
      if (int(i) != p.indices) {
        in.skip(prop.type, std::uint64_t(n));
      } else {
        list(in, prop.type, std::uint64_t(n), e, p.role, uint32_t(in.context.record));
      }
    }
    if (p.role == Role::vertex) positions_.push_back(pos);
  }

  // -1 ends a strip; in an unsigned binary list it reads as the type's largest value.
  static bool is_restart(std::int64_t v, PlyType t) {
    switch (t) {
      case PlyType::uint8:
        return v == 0xff || v == -1;
      case PlyType::uint16:
        return v == 0xffff || v == -1;
      case PlyType::uint32:
        return v == 0xffffffffll || v == -1;
      default:
        return v == -1;
    }
  }

  template <typename Values>
  void list(Values& in, PlyType type, std::uint64_t n, const PlyElement& e, Role role,
            std::uint32_t record) {
    if (role == Role::face && n < 3)
      in.fail_last(fmt::format("a face needs at least 3 vertices, this one has {}", n));
    corners_.clear();
    for (std::uint64_t k = 0; k < n; ++k) {
      const std::int64_t v = in.integer(type);
      if (role == Role::strips && is_restart(v, type)) {
        strip(e, record);
        corners_.clear();
        continue;
      }
      if (v < 0 || std::uint64_t(v) >= vertex_count_)
        in.fail_last(fmt::format("vertex index {} is out of range: the file has {} vertices", v,
                                 vertex_count_));
      corners_.push_back(std::uint32_t(v));
    }
    if (role == Role::strips) {
      strip(e, record);
    } else {
      // Polygons are fan-triangulated around their first corner.
      for (std::size_t k = 1; k + 1 < corners_.size(); ++k)
        triangle(corners_[0], corners_[k], corners_[k + 1], e, record);
    }
  }

  // Every other triangle of a strip is flipped so that all keep the strip's winding.
  void strip(const PlyElement& e, std::uint32_t record) {
    for (std::size_t k = 2; k < corners_.size(); ++k) {
      const bool odd = (k - 2) % 2 == 1;
      const std::uint32_t a = corners_[odd ? k - 1 : k - 2], b = corners_[odd ? k - 2 : k - 1];
      triangle(a, b, corners_[k], e, record);
    }
  }

  const SourceFile& src_;
  const PlyHeader& header_;
  std::vector<ElementPlan> plans_;
  std::uint64_t vertex_count_ = 0;
  std::vector<Vec3f> positions_;
  TriangleCollector& out_;
  bool vertices_read_ = false, direct_ = false;
  std::vector<PlyTriangle> deferred_;
  std::vector<TriangleRun> runs_;
  std::vector<std::uint32_t> corners_;
};

}  // namespace

void load_ply(const SourceFile& src, TriangleCollector& out) {
  const PlyHeader header = parse_ply_header(src);
  PlyReader reader(src, header, out);
  std::string trailing;
  if (header.format == PlyFormat::ascii) {
    PlyAsciiValues in(src, header.body_offset, header.header_lines + 1);
    reader.read(in);
    trailing = in.trailing();
  } else {
    PlyBinaryValues in(src, header.body_offset, header.format == PlyFormat::binary_big_endian);
    reader.read(in);
    trailing = in.trailing();
  }
  reader.emit_deferred();
  if (!trailing.empty()) out.warn(trailing);
}

}  // namespace epobvh::detail
