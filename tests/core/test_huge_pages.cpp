#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

namespace {

struct Probe {
  std::string tunables;
  long huge_kb = -1;
};

// The probe run with GLIBC_TUNABLES as given (unset: nullptr).
Probe run_probe(const char* tunables) {
  const std::string env = tunables ? "env GLIBC_TUNABLES=" + std::string(tunables) + " "
                                   : std::string("env -u GLIBC_TUNABLES ");
  FILE* p = popen((env + EPOBVH_HUGE_PAGES_PROBE).c_str(), "r");
  EXPECT_NE(p, nullptr);
  if (!p) return {};
  std::array<char, 512> line{};
  Probe r;
  if (std::fgets(line.data(), int(line.size()), p)) r.tunables = line.data();
  if (!r.tunables.empty() && r.tunables.back() == '\n') r.tunables.pop_back();
  if (std::fgets(line.data(), int(line.size()), p)) r.huge_kb = std::stol(line.data());
  EXPECT_EQ(pclose(p), 0);
  return r;
}

// The kernel's transparent huge page mode: "[always]", "[madvise]" (to memory that asks for
// them) or "[never]"; empty where it cannot say.
std::string kernel_huge_pages() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string s;
  std::getline(f, s);
  for (const char* mode : {"[always]", "[madvise]", "[never]"})
    if (s.find(mode) != std::string::npos) return mode;
  return "";
}

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__)
  return true;  // the sanitizer's allocator, not glibc's, serves malloc
#else
  return false;
#endif
}

}  // namespace

TEST(HugePages, TheProgramRunsAgainWithTheTunableAdded) {
  EXPECT_EQ(run_probe(nullptr).tunables, "glibc.malloc.hugetlb=1");
  EXPECT_EQ(run_probe("glibc.malloc.arena_max=2").tunables,
            "glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1");
}

TEST(HugePages, ATunableTheUserSetIsKept) {
  EXPECT_EQ(run_probe("glibc.malloc.hugetlb=0").tunables, "glibc.malloc.hugetlb=0");
}

TEST(HugePages, FreshMemoryIsOnHugePages) {
  const std::string mode = kernel_huge_pages();
  if (mode != "[madvise]" && mode != "[always]") GTEST_SKIP() << "no huge pages here";
  if (sanitized()) GTEST_SKIP() << "not glibc's malloc";
  EXPECT_GE(run_probe(nullptr).huge_kb, 32 << 10);
  // Where the kernel gives them only to memory that asks, it is the tunable that asks.
  if (mode == "[madvise]") EXPECT_EQ(run_probe("glibc.malloc.hugetlb=0").huge_kb, 0);
}
