// arrangements_detail.h -- test access to internals of Plane_arrangement (src/arrangements.cpp).
#pragma once

#include "penumbra/arrangements.h"

namespace penumbra::detail {

struct Arrangement_test_access {
  // With `on`, label_faces tests each candidate sample point against every edge of the
  // arrangement (box test first) instead of the edges its Box_index reports: the reference the
  // tests compare with (the same sample points, so the same labels).
  static void set_all_pairs_sample_search(Plane_arrangement& arrangement, bool on);
};

}  // namespace penumbra::detail
