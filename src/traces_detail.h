// traces_detail.h -- internals of traces.cpp shared with the tests.
#pragma once

#include "penumbra/traces.h"

#include <vector>

namespace penumbra::detail {

// trim_by_light_vertices (traces.h); with `all_pairs`, every box of a trace is tested against
// every shadow polygon of every light point (the reference the tests compare with: the same
// traces); without, only against the polygons whose boxes it meets (a Box_index per light point).
std::vector<Trace> trim_by_light_vertices(const Scene& scene, const std::vector<Trace>& traces, bool all_pairs);

}  // namespace penumbra::detail
