// Runs use_huge_pages(), then prints GLIBC_TUNABLES as the program then sees it and how many KiB
// of its memory are on huge pages after it touched 64 MiB of fresh memory.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "epobvh/core/huge_pages.h"

int main(int, char** argv) {
  epobvh::use_huge_pages(argv);
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::size_t size = std::size_t(64) << 20;
  const std::unique_ptr<char[]> block(new char[size]);
  volatile char* touch = block.get();  // written, so that the pages exist
  for (std::size_t i = 0; i < size; i += 4096) touch[i] = 1;
  std::ifstream rollup("/proc/self/smaps_rollup");
  long huge_kb = -1;
  for (std::string key; rollup >> key;) {
    if (key == "AnonHugePages:") rollup >> huge_kb;
    rollup.ignore(1 << 10, '\n');
  }
  std::printf("%s\n%ld\n", tunables ? tunables : "", huge_kb);
}
