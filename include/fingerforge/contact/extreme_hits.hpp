#pragma once
// SPEC §3's extreme-hit rule, written once for the exact section, the point band and the
// brute-force reference: along a tip line, the first hit is the smallest s and the last the
// largest; hits within kEdgeTieMm of an extreme are one hit on an edge or vertex, and of
// those the contact takes the face that faces the finger most (for the first the least
// n_out·x_g, for the last the greatest), ties to the lower index. The choice does not depend
// on the order in which the hits are visited.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fingerforge/contact/section.hpp"

namespace fingerforge {

// `visit(emit)` calls `emit(s, n_out·x_g, item)` (item: an `Item`) for every hit; it is
// called twice (the extremes, then the ties). `id(item)` is the item's index (face or
// point) and `normal(item)` its outward unit normal.
template <class Item, class Visit, class Id, class Normal>
LineHits select_extreme_hits(const Visit& visit, const Id& id, const Normal& normal) {
  double smin = INFINITY, smax = -INFINITY;
  visit([&](double s, double, const Item&) {
    smin = std::min(smin, s);
    smax = std::max(smax, s);
  });
  LineHits out;
  if (smin == INFINITY) return out;
  const Item* bf = nullptr;
  const Item* bl = nullptr;
  double bf_dot = 0, bl_dot = 0;
  visit([&](double s, double d, const Item& g) {
    if (s <= smin + kEdgeTieMm && (bf == nullptr || d < bf_dot || (d == bf_dot && id(g) < id(*bf)))) {
      bf = &g;
      bf_dot = d;
    }
    if (s >= smax - kEdgeTieMm && (bl == nullptr || d > bl_dot || (d == bl_dot && id(g) < id(*bl)))) {
      bl = &g;
      bl_dot = d;
    }
  });
  out.first = {true, smin, normal(*bf), id(*bf)};
  out.last = {true, smax, normal(*bl), id(*bl)};
  return out;
}

// The same for a section's segments and a band's points: their index is hit_index(item)
// (section.hpp, point_band.hpp) and their normal item.n_out_O.
template <class Item, class Visit>
LineHits select_extreme_hits(const Visit& visit) {
  return select_extreme_hits<Item>(
      visit, [](const Item& g) { return hit_index(g); }, [](const Item& g) { return g.n_out_O; });
}

}  // namespace fingerforge
