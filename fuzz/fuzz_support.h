#pragma once
// What every fuzz target shares. A reader given any bytes must either return a valid result or
// throw InputError (core/error.h); any other exception is as much a finding as a crash, so it
// aborts, and libFuzzer keeps the input that caused it.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>

#include "epobvh/core/error.h"
#include "epobvh/core/hash.h"

namespace epobvh::fuzz {

[[noreturn]] inline void finding(const char* what, const char* detail = "") {
  std::fprintf(stderr, "epobvh fuzz finding: %s %s\n", what, detail);
  std::fflush(stderr);
  std::abort();
}

inline void check(bool ok, const char* what) {
  if (!ok) finding("invalid result:", what);
}

// Runs `read`, which validates what it read with check(); an InputError is the clear error the
// readers promise and ends the input quietly.
template <typename Read>
void clear_error_or_valid(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception of type %s: %s\n", typeid(e).name(), e.what());
    finding("an exception other than InputError");
  } catch (...) {
    finding("a thrown value that is not a std::exception");
  }
}

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The readers take paths (the format is partly chosen by the extension), so the input goes to a
// file of this process's own directory under TMPDIR; scripts/fuzz.sh points TMPDIR at a scratch
// directory it removes.
inline std::string write_input(std::string_view bytes, const std::string& name) {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("epobvh_fuzz_" + std::to_string(getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::string path = (dir / name).string();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) finding("cannot write the input file", path.c_str());
  return path;
}

// The .bvh and ray files end with an FNV-1a checksum of everything before it, which random
// mutation almost never gets right; the targets also read each input with the checksum made
// right, so that the structure behind it is fuzzed too.
inline std::string with_checksum(std::string_view bytes) {
  std::string s(bytes);
  if (s.size() < 8) return s;
  Fnv1a h;
  h.bytes(s.data(), s.size() - 8);
  s.replace(s.size() - 8, 8, reinterpret_cast<const char*>(&h.h), 8);
  return s;
}

}  // namespace epobvh::fuzz
