#include "epobvh/core/parallel.h"

#include <tbb/info.h>

namespace epobvh {

ThreadLimit::ThreadLimit(int threads)
    : threads_(threads > 0 ? threads : tbb::info::default_concurrency()),
      control_(std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                     std::size_t(threads_))) {}

}  // namespace epobvh
