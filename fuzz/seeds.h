#pragma once
// The seed corpora, written by make_seeds into DIR/TARGET/NAME: the small scenes and strings of
// the tests, and files of our own binary formats written by the library itself, so that nothing
// large is committed and the seeds follow the formats when they change.

#include <map>
#include <string>

namespace epobvh::fuzz {

using Corpus = std::map<std::string, std::string>;  // file name -> bytes

Corpus obj_seeds();
Corpus ply_seeds();  // ascii, binary little and big endian
Corpus gltf_seeds();
Corpus gzip_seeds();  // in the gzip target's encoding: a mode byte, a cut byte, a scene
Corpus binary_seeds(const std::string& target);  // "bvh" or "rays", through the writers
Corpus text_seeds(const std::string& target, const std::string& source_dir);

}  // namespace epobvh::fuzz
