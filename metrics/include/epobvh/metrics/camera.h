#pragma once
// The pinhole camera of the primary rays.

#include <cstdint>
#include <string>
#include <string_view>

#include "epobvh/core/box.h"

namespace epobvh {

struct Camera {
  Vec3f eye{0, 0, 1};
  Vec3f target{0, 0, 0};
  Vec3f up{0, 1, 0};
  float fov_y = 60;  // vertical field of view, degrees
  bool operator==(const Camera&) const = default;
};

// Looks at the centre of `bounds` from outside: from the direction (0.3, 0.4, 1) (normalised;
// y is up) at the distance where the bounding sphere fills the vertical field of view.
Camera default_camera(const Boxf& bounds);

// Parses "eye=X,Y,Z target=X,Y,Z up=X,Y,Z fov=DEG" (entries separated by spaces, ';' or new
// lines, '#' starts a comment; omitted entries keep `base`'s value, and no key may be given
// twice). `source` names the text in
// errors: "--camera" or a file name, with the line number for files. Throws InputError.
Camera parse_camera(std::string_view text, std::string_view source, const Camera& base);
// Reads a per-scene camera file in the same syntax.
Camera read_camera(const std::string& path, const Camera& base);
// The entries of a camera file, checked as read_camera() does, as one line of parse_camera()
// text without comments: "eye=1,2,3 target=0,0,0".
std::string read_camera_entries(const std::string& path, const Camera& base);

// The word that asks for default_camera()'s view where a camera is given as text (--camera,
// a config's `camera`), overriding a scene's sidecar camera.
inline constexpr std::string_view kOutsideCamera = "outside";

// A scene file's sidecar camera file: the path without ".gz" and then its last extension, plus
// ".camera" ("a/sibenik.ply.gz" -> "a/sibenik.camera"). "" for a "builtin:" spec.
std::string camera_sidecar_path(std::string_view scene_spec);

// Where the camera of a scene's primary rays comes from, highest first: `text` (parse_camera
// syntax over `file`'s keys, or kOutsideCamera), `file`, the sidecar of the scene when that file
// exists, default_camera() of the bounds. Omitted keys come from the outside view.
struct CameraChoice {
  std::string text;
  std::string text_source = "--camera";  // names `text` in errors
  std::string file;
};
// Throws InputError naming the text or the file (and line) of a malformed camera, or when `text`
// is kOutsideCamera and `file` is also given.
Camera choose_camera(const CameraChoice& choice, std::string_view scene_spec, const Boxf& bounds);

// The direction of the ray through pixel (x, y) of a width x height image (row 0 at the top),
// through the pixel centre; normalised.
struct CameraFrame {
  Vec3f eye, forward, right, up;  // right and up scaled to the image plane at distance 1
  float width = 1, height = 1;
  Vec3f direction(std::uint32_t x, std::uint32_t y) const;
};
// Throws InputError when eye == target, up is parallel to the view direction, fov_y is not in
// (0, 180), the eye or the target is outside kMaxRayCoordinate, or they are too close for float
// resolution to give the view direction (coordinate_range.h, docs/traversal.md).
CameraFrame frame(const Camera& camera, std::uint32_t width, std::uint32_t height);

}  // namespace epobvh
