// Cross-section at the contact plane and tip-line queries on it (SPEC §3, §4).
#include "fingerforge/contact/section.hpp"

#include <algorithm>
#include <cmath>

#include "fingerforge/contact/extreme_hits.hpp"
#include "fingerforge/core/error.hpp"

namespace fingerforge {

namespace {

// The crossing of edge (p, q) with the plane, computed from the lexicographically smaller
// endpoint so that the two faces sharing the edge get bitwise the same point.
Vec2 edge_crossing(const Vec3& p, double dp, const Vec3& q, double dq) {
  const bool swap = std::lexicographical_compare(q.data(), q.data() + 3, p.data(), p.data() + 3);
  const Vec3& a = swap ? q : p;
  const Vec3& b = swap ? p : q;
  const double da = swap ? dq : dp;
  const double db = swap ? dp : dq;
  const double t = da / (da - db);
  return {a.x() + t * (b.x() - a.x()), a.y() + t * (b.y() - a.y())};
}

}  // namespace

Section cross_section(const TriangleMesh& mesh, double z_c) {
  Section sec;
  sec.z_c = z_c;
  for (std::uint32_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3* p[3] = {&mesh.vertices[t[0]], &mesh.vertices[t[1]], &mesh.vertices[t[2]]};
    const double d[3] = {p[0]->z() - z_c, p[1]->z() - z_c, p[2]->z() - z_c};
    if (d[0] == 0 && d[1] == 0 && d[2] == 0) continue;  // in the plane: parallel to every line
    if ((d[0] > 0 && d[1] > 0 && d[2] > 0) || (d[0] < 0 && d[1] < 0 && d[2] < 0)) continue;
    Vec2 pts[3];
    int n = 0;
    for (int i = 0; i < 3; ++i) {
      if (d[i] == 0) pts[n++] = p[i]->head<2>();
    }
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      if ((d[i] < 0 && d[j] > 0) || (d[i] > 0 && d[j] < 0)) pts[n++] = edge_crossing(*p[i], d[i], *p[j], d[j]);
    }
    if (n == 0) continue;
    Vec3 nrm = (*p[1] - *p[0]).cross(*p[2] - *p[0]);
    const double len = nrm.norm();
    if (!(len > 0)) continue;  // zero-area faces were dropped on load; be safe anyway
    SectionSegment seg;
    seg.a = pts[0];
    seg.b = n > 1 ? pts[1] : pts[0];
    seg.n_out_O = nrm / len;
    seg.face = f;
    sec.segments.push_back(seg);
  }
  return sec;
}

namespace {

struct Projected {
  double l0, l1;   // lateral offsets of the endpoints, l0 ≤ l1
  double s0, s1;   // positions along x_g at l0 and l1
  double n_dot_x;  // n_out · x_g
};

// The same arithmetic for the sorted and the direct queries, so both give bitwise the same hits.
Projected project(const SectionSegment& g, double c, double sn) {
  const double sa = g.a.x() * c + g.a.y() * sn;
  const double la = -g.a.x() * sn + g.a.y() * c;
  const double sb = g.b.x() * c + g.b.y() * sn;
  const double lb = -g.b.x() * sn + g.b.y() * c;
  Projected p;
  if (la <= lb) {
    p.l0 = la, p.l1 = lb, p.s0 = sa, p.s1 = sb;
  } else {
    p.l0 = lb, p.l1 = la, p.s0 = sb, p.s1 = sa;
  }
  p.n_dot_x = g.n_out_O.x() * c + g.n_out_O.y() * sn;
  return p;
}

// Where the line at lateral offset l meets the segment, if it does.
bool s_at(const Projected& g, double l, double& out) {
  if (l < g.l0 || l > g.l1) return false;
  if (g.l0 == g.l1) {
    if (g.s0 != g.s1) return false;  // parallel to the line: not hit
    out = g.s0;                      // the face touches the plane at one point
    return true;
  }
  if (l == g.l0) {
    out = g.s0;
  } else if (l == g.l1) {
    out = g.s1;
  } else {
    out = g.s0 + (g.s1 - g.s0) * ((l - g.l0) / (g.l1 - g.l0));
  }
  return true;
}

// The sup of s over the segments' points whose lateral offset lies in the open strip
// (lo, hi), one segment at a time: the same arithmetic for the sorted and the indexed queries.
struct StripSup {
  double best = -INFINITY;
  bool any = false;
  void add(const Projected& g, double lo_l, double hi_l) {
    if (!(g.l1 > lo_l && g.l0 < hi_l)) return;
    any = true;
    if (g.l0 == g.l1) {
      best = std::max({best, g.s0, g.s1});
      return;
    }
    // s is linear in l: its sup over the clipped piece is at one of the clip ends.
    const double a = std::max(g.l0, lo_l);
    const double b = std::min(g.l1, hi_l);
    const double k = (g.s1 - g.s0) / (g.l1 - g.l0);
    const double sa = a == g.l0 ? g.s0 : g.s0 + k * (a - g.l0);
    const double sb = b == g.l1 ? g.s1 : g.s0 + k * (b - g.l0);
    best = std::max({best, sa, sb});
  }
  [[nodiscard]] std::optional<double> value() const { return any ? std::optional<double>(best) : std::nullopt; }
};

}  // namespace

OrientedSection::OrientedSection(const Section& section, double theta)
    : section_(&section), theta_(theta), c_(std::cos(theta)), s_(std::sin(theta)) {
  segs_.reserve(section.segments.size());
  for (std::uint32_t i = 0; i < section.segments.size(); ++i) {
    const Projected p = project(section.segments[i], c_, s_);
    Seg seg{p.l0, p.l1, p.s0, p.s1, p.n_dot_x, i};
    // With a margin, so that a rounded l1 − l0 never hides a candidate from the search.
    max_len_ = std::max(max_len_, (seg.l1 - seg.l0) * (1 + 1e-12) + 1e-9);
    segs_.push_back(seg);
  }
  std::sort(segs_.begin(), segs_.end(), [](const Seg& a, const Seg& b) {
    return a.l0 != b.l0 ? a.l0 < b.l0 : a.index < b.index;
  });
}

LineHits OrientedSection::hits(double l) const {
  // Candidates have l0 in [l − max_len, l].
  auto lo = std::lower_bound(segs_.begin(), segs_.end(), l - max_len_, [](const Seg& s, double v) { return s.l0 < v; });
  auto hi = std::upper_bound(lo, segs_.end(), l, [](double v, const Seg& s) { return v < s.l0; });
  return select_extreme_hits<SectionSegment>([&](const auto& emit) {
    for (auto it = lo; it != hi; ++it) {
      const Projected p{it->l0, it->l1, it->s0, it->s1, it->n_dot_x};
      double s;
      if (s_at(p, l, s)) emit(s, it->n_dot_x, section_->segments[it->index]);
    }
  });
}

LineHits section_hits(const Section& section, double theta, double lateral) {
  const double c = std::cos(theta), sn = std::sin(theta);
  return select_extreme_hits<SectionSegment>([&](const auto& emit) {
    for (const SectionSegment& g : section.segments) {
      const Projected p = project(g, c, sn);
      double s;
      if (s_at(p, lateral, s)) emit(s, p.n_dot_x, g);
    }
  });
}

SectionIndex::SectionIndex(const Section& section) : section_(&section) {
  const std::size_t n = section.segments.size();
  order_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) order_[i] = i;
  double extent = 0.0;
  for (const SectionSegment& g : section.segments) {
    extent = std::max({extent, std::abs(g.a.x()), std::abs(g.a.y()), std::abs(g.b.x()), std::abs(g.b.y())});
  }
  margin_ = 1e-9 * (extent + 1.0);
  if (n == 0) return;
  // Median splits along the longer box side; leaves of up to 4 segments.
  struct Build {
    std::uint32_t node, begin, end;
  };
  auto box_of = [&](std::uint32_t b, std::uint32_t e, Vec2& lo, Vec2& hi) {
    lo = Vec2(INFINITY, INFINITY);
    hi = Vec2(-INFINITY, -INFINITY);
    for (std::uint32_t k = b; k < e; ++k) {
      const SectionSegment& g = section.segments[order_[k]];
      lo = lo.cwiseMin(g.a).cwiseMin(g.b);
      hi = hi.cwiseMax(g.a).cwiseMax(g.b);
    }
  };
  nodes_.push_back({});
  std::vector<Build> stack{{0, 0, static_cast<std::uint32_t>(n)}};
  while (!stack.empty()) {
    const Build b = stack.back();
    stack.pop_back();
    Node node;
    box_of(b.begin, b.end, node.lo, node.hi);
    if (b.end - b.begin <= 2) {
      node.first = b.begin;
      node.count = b.end - b.begin;
      nodes_[b.node] = node;
      continue;
    }
    const int axis = (node.hi.x() - node.lo.x()) >= (node.hi.y() - node.lo.y()) ? 0 : 1;
    const std::uint32_t mid = b.begin + (b.end - b.begin) / 2;
    std::nth_element(order_.begin() + b.begin, order_.begin() + mid, order_.begin() + b.end,
                     [&](std::uint32_t x, std::uint32_t y) {
                       const SectionSegment& gx = section.segments[x];
                       const SectionSegment& gy = section.segments[y];
                       const double cx = gx.a[axis] + gx.b[axis], cy = gy.a[axis] + gy.b[axis];
                       return cx != cy ? cx < cy : x < y;
                     });
    node.first = static_cast<std::uint32_t>(nodes_.size());
    node.count = 0;
    nodes_[b.node] = node;
    nodes_.push_back({});
    nodes_.push_back({});
    stack.push_back({node.first, b.begin, mid});
    stack.push_back({node.first + 1, mid, b.end});
  }
}

template <class Visit>
void SectionIndex::walk_band(double c, double sn, double lo, double hi, const Visit& visit) const {
  // Depth ≤ ⌈log2 n⌉ + 1 ≤ 33 for 32-bit indices; each level leaves one node on the stack.
  std::uint32_t stack[64];
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    // Lateral range of the box: l = −x·sin θ + y·cos θ is linear, so its corners bound it.
    const double a = -node.lo.x() * sn, b = -node.hi.x() * sn;
    const double e = node.lo.y() * c, f = node.hi.y() * c;
    if (hi < std::min(a, b) + std::min(e, f) - margin_ || lo > std::max(a, b) + std::max(e, f) + margin_) continue;
    if (node.count == 0) {
      FF_ASSERT(top + 2 <= 64, "section index deeper than its bound");
      stack[top++] = node.first;
      stack[top++] = node.first + 1;
      continue;
    }
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) visit(section_->segments[order_[k]]);
  }
}

LineHits SectionIndex::hits(double theta, double l) const {
  if (section_ == nullptr || nodes_.empty()) return {};
  const double c = std::cos(theta), sn = std::sin(theta);
  // Walks the boxes the line crosses and calls emit for every hit segment.
  auto walk = [&](const auto& emit) {
    walk_band(c, sn, l, l, [&](const SectionSegment& g) {
      const Projected p = project(g, c, sn);
      double s;
      if (s_at(p, l, s)) emit(s, p.n_dot_x, g);
    });
  };
  // One walk into a small buffer; a line that meets more segments than it holds (a long
  // wall cut into many pieces along the line) walks again for each of the rule's two passes.
  struct Hit {
    double s, d;
    const SectionSegment* g;
  };
  constexpr std::size_t kBuf = 64;
  Hit buf[kBuf];
  std::size_t n = 0;
  bool overflow = false;
  walk([&](double s, double d, const SectionSegment& g) {
    if (n < kBuf) buf[n++] = {s, d, &g};
    else overflow = true;
  });
  if (overflow) return select_extreme_hits<SectionSegment>(walk);
  return select_extreme_hits<SectionSegment>([&](const auto& emit) {
    for (std::size_t i = 0; i < n; ++i) emit(buf[i].s, buf[i].d, *buf[i].g);
  });
}

std::optional<double> OrientedSection::max_s_in_open_strip(double lo_l, double hi_l) const {
  if (!(hi_l > lo_l)) return std::nullopt;
  // Segments meeting the open strip: l1 > lo and l0 < hi, so l0 in (lo − max_len, hi).
  auto first = std::lower_bound(segs_.begin(), segs_.end(), lo_l - max_len_,
                                [](const Seg& s, double v) { return s.l0 < v; });
  auto last = std::lower_bound(first, segs_.end(), hi_l, [](const Seg& s, double v) { return s.l0 < v; });
  StripSup sup;
  for (auto it = first; it != last; ++it) sup.add({it->l0, it->l1, it->s0, it->s1, it->n_dot_x}, lo_l, hi_l);
  return sup.value();
}

std::optional<double> SectionIndex::max_s_in_open_strip(double theta, double lo_l, double hi_l) const {
  if (!(hi_l > lo_l) || section_ == nullptr || nodes_.empty()) return std::nullopt;
  const double c = std::cos(theta), sn = std::sin(theta);
  StripSup sup;
  walk_band(c, sn, lo_l, hi_l, [&](const SectionSegment& g) { sup.add(project(g, c, sn), lo_l, hi_l); });
  return sup.value();
}

}  // namespace fingerforge
