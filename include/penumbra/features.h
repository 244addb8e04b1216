// penumbra/features.h -- features of scene objects and oriented lines: what nodes, arcs and germs
// are made of.
//
// Concept: a Feature names a vertex or an edge of one scene object (indices into Scene::objects
// and into that object's Polytope vertices or edges); an Oriented_line is a line with a
// direction, looked along from its origin side.
// Invariants: features order by object, then vertices before edges, then index (so a sorted list
// of features is canonical); an Oriented_line's direction is not the zero vector wherever a
// function requires a line.
// Exact: points and directions are rational (Kernel, kernel.h).
#pragma once

#include "penumbra/kernel.h"

namespace penumbra {

// A feature of a scene object: a vertex or an edge (indices into the object's Polytope).
struct Feature {
  int object = -1;  // index into Scene::objects
  bool is_vertex = false;
  int index = -1;   // into Polytope::vertices or Polytope::edges
  bool operator==(const Feature& o) const { return object == o.object && is_vertex == o.is_vertex && index == o.index; }
  bool operator<(const Feature& o) const {
    if (object != o.object) return object < o.object;
    if (is_vertex != o.is_vertex) return is_vertex;  // vertices first
    return index < o.index;
  }
};

// An oriented ray: the line through `point` with direction `direction`, looked along from its
// origin side (points point - s * direction for large s are "behind the viewer").
struct Oriented_line {
  Point_3 point;
  Vector_3 direction;
};

}  // namespace penumbra
