#pragma once

namespace epobvh {

// Puts malloc's large blocks on transparent huge pages for the rest of the program, by running it
// again with glibc's start-up tunable glibc.malloc.hugetlb=1 added to GLIBC_TUNABLES. A large
// build touches gigabytes of fresh memory, and a page fault per 4 KiB is a large share of its
// time; with 2 MiB pages it is gone, and the trees are the same. Call it first in main(), before
// threads or files exist. It returns, changing nothing, where glibc.malloc.hugetlb is set
// already (by the user: glibc.malloc.hugetlb=0 keeps small pages), where the program cannot be
// run again, and off Linux and glibc.
void use_huge_pages(char** argv);

}  // namespace epobvh
