// Wavefront OBJ: positions from `v`, polygons from `f`, every other statement ignored.
//
// Hand-written rather than through assimp because errors must name the line, and because
// assimp's OBJ importer builds materials, normals and a node graph we would throw away.

#include <fmt/format.h>

#include <string>
#include <vector>

#include "loaders.h"
#include "text_scan.h"

namespace epobvh::detail {
namespace {

struct ObjTriangle {
  std::int64_t v[3];  // 0-based; positive indices may refer to vertices defined later
  std::uint64_t line;
};

class ObjParser {
 public:
  explicit ObjParser(const SourceFile& src) : src_(src) {}

  void parse() {
    LineReader lines(src_.bytes);
    std::string_view text;
    while (lines.next(text)) {
      line_ = lines.line();
      text = text.substr(0, text.find('#'));
      const std::string_view keyword = next_token(text);
      if (keyword == "v") {
        vertex(text);
      } else if (keyword == "f") {
        face(text);
      }
    }
  }

  void emit(TriangleCollector& out) const {
    out.reserve(triangles_.size());
    for (const ObjTriangle& t : triangles_) {
      Vec3f p[3];
      for (int k = 0; k < 3; ++k) {
        if (t.v[k] >= std::int64_t(positions_.size()))
          src_.fail_line(t.line, fmt::format("vertex index {} is out of range: the file has {} "
                                             "vertices",
                                             t.v[k] + 1, positions_.size()));
        p[k] = positions_[t.v[k]];
      }
      out.add(Triangle{p[0], p[1], p[2]}, [&] { return fmt::format("line {}", t.line); });
    }
  }

 private:
  void vertex(std::string_view rest) {
    Vec3f p;
    for (int k = 0; k < 3; ++k) {
      const std::string_view tok = next_token(rest);
      if (tok.empty()) src_.fail_line(line_, "'v' needs three coordinates");
      NumberError why = NumberError::none;
      const auto value = parse_number<float>(tok, &why);
      if (why == NumberError::range)
        src_.fail_line(line_, fmt::format("number '{}' in 'v' is out of float range", tok));
      if (!value) src_.fail_line(line_, fmt::format("bad number '{}' in 'v'", tok));
      p[k] = *value;
    }
    positions_.push_back(p);  // a fourth value (w) or vertex colours are ignored
  }

  // One corner "a", "a/b", "a//c" or "a/b/c"; only the position index a is used. The rule: at
  // most three '/'-separated fields, each an integer, and only the middle one may be empty
  // ("a//c"), so "1/" and "1//" are both bad.
  std::int64_t corner(std::string_view tok) const {
    std::string_view fields[3];
    std::size_t n = 0;
    for (std::string_view rest = tok;; ++n) {
      const std::size_t slash = rest.find('/');
      if (n == 3) bad_corner(tok);
      fields[n] = rest.substr(0, slash);
      if (slash == std::string_view::npos) break;
      rest.remove_prefix(slash + 1);
    }
    for (std::size_t k = 0; k <= n; ++k) {
      const bool may_be_empty = k == 1 && n == 2;
      if (fields[k].empty() ? !may_be_empty : !parse_number<std::int64_t>(fields[k]))
        bad_corner(tok);
    }
    return position_index(*parse_number<std::int64_t>(fields[0]));
  }

  [[noreturn]] void bad_corner(std::string_view tok) const {
    src_.fail_line(line_,
                   fmt::format("bad face corner '{}' (corners are a, a/b, a//c or a/b/c, each "
                               "an integer)",
                               tok));
  }

  // OBJ indices are 1-based; negative ones count back from the last vertex read so far.
  std::int64_t position_index(std::int64_t index) const {
    if (index == 0) src_.fail_line(line_, "vertex index 0 (OBJ indices start at 1)");
    if (index > 0) return index - 1;
    const std::int64_t count = std::int64_t(positions_.size());
    if (index < -count)
      src_.fail_line(line_, fmt::format("relative vertex index {} reaches before the first "
                                        "vertex: only {} vertices so far",
                                        index, count));
    return count + index;
  }

  // Polygons are fan-triangulated around their first corner, as the OBJ writers we know expect.
  void face(std::string_view rest) {
    corners_.clear();
    for (std::string_view tok = next_token(rest); !tok.empty(); tok = next_token(rest))
      corners_.push_back(corner(tok));
    if (corners_.size() < 3)
      src_.fail_line(
          line_, fmt::format("a face needs at least 3 corners, this one has {}", corners_.size()));
    for (std::size_t k = 1; k + 1 < corners_.size(); ++k)
      triangles_.push_back({{corners_[0], corners_[k], corners_[k + 1]}, line_});
  }

  const SourceFile& src_;
  std::uint64_t line_ = 0;
  std::vector<Vec3f> positions_;
  std::vector<ObjTriangle> triangles_;
  std::vector<std::int64_t> corners_;
};

}  // namespace

void load_obj(const SourceFile& src, TriangleCollector& out) {
  ObjParser parser(src);
  parser.parse();
  parser.emit(out);
}

}  // namespace epobvh::detail
