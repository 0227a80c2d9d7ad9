#pragma once

namespace epobvh {

// The cost constants of the SAH and EPO (Aila, Karras and Laine 2013): c_t for a ray-box test of
// an inner node, c_i for one ray-triangle test. The defaults are that paper's.
struct CostConstants {
  double c_t = 1.2;
  double c_i = 1.0;
};

}  // namespace epobvh
