#include "fingerforge/grasp/epsilon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <vector>

#include "fingerforge/core/error.hpp"

// Qhull's C++ headers do not compile as C++20 (DEPENDENCIES.md): the reentrant C API. Included
// last: it defines macros (True, False, FORALLfacets, …).
extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace fingerforge::grasp {

void EpsilonOptions::validate() const {
  if (cone_edges < 3) {
    throw InputError("cone_edges: expected an integer >= 3, found " + std::to_string(cone_edges));
  }
  if (cone_edges > kMaxConeEdges) {
    throw InputError("cone_edges: expected an integer >= 3 (at most " + std::to_string(kMaxConeEdges) + "), found " +
                     std::to_string(cone_edges));
  }
  if (!(std::isfinite(torque_scale) && torque_scale > 0.0)) {
    std::ostringstream m;
    m << "torque_scale: expected a positive length in mm, found " << torque_scale;
    throw InputError(m.str());
  }
}

std::string_view to_string(EpsilonStatus status) {
  switch (status) {
    case EpsilonStatus::ok: return "ok";
    case EpsilonStatus::degenerate: return "degenerate";
    case EpsilonStatus::qhull_error: return "qhull_error";
  }
  return "qhull_error";
}

namespace {

// Qhull writes its diagnostics to a FILE*; give it an in-memory one so that nothing reaches
// stdout or stderr, and keep the text for EpsilonResult::message.
class MemoryStream {
 public:
  MemoryStream() : file_(open_memstream(&buffer_, &size_)) {}
  ~MemoryStream() {
    if (file_ != nullptr) std::fclose(file_);
    std::free(buffer_);
  }
  MemoryStream(const MemoryStream&) = delete;
  MemoryStream& operator=(const MemoryStream&) = delete;
  [[nodiscard]] FILE* file() const { return file_; }
  [[nodiscard]] std::string text() {
    if (file_ == nullptr) return {};
    std::fflush(file_);
    return buffer_ != nullptr ? std::string(buffer_, size_) : std::string();
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  FILE* file_ = nullptr;
};

template <int N>
EpsilonStatus ferrari_canny_of(const ContactSetOf<N>& contacts, double mu, const EpsilonOptions& options,
                               EpsilonResult& result) {
  result = EpsilonResult{};
  options.validate();
  if (!(std::isfinite(mu) && mu > 0.0)) {
    std::ostringstream m;
    m << "mu: expected a friction coefficient > 0, found " << mu;
    throw InputError(m.str());
  }
  validate_contacts(contacts);

  const int m = options.cone_edges;
  const int count = N * m;
  std::vector<coordT> points(static_cast<std::size_t>(6 * count));
  double max_norm = 0.0;
  for (int i = 0; i < N; ++i) {
    const Mat3 R = contact_frame(contacts[i].n_O);
    for (int j = 0; j < m; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / m;
      const Vec3 f = R.col(0) + mu * (std::cos(phi) * R.col(1) + std::sin(phi) * R.col(2));
      const Vec3 tau = contacts[i].p_O.cross(f) / options.torque_scale;
      coordT* w = points.data() + 6 * (i * m + j);
      for (int r = 0; r < 3; ++r) {
        w[r] = f(r);
        w[3 + r] = tau(r);
      }
      max_norm = std::max(max_norm, std::sqrt(f.squaredNorm() + tau.squaredNorm()));
    }
  }

  MemoryStream sink;
  if (sink.file() == nullptr) {
    result.message = "cannot open an in-memory stream for Qhull's messages";
    return result.status = EpsilonStatus::qhull_error;
  }
  auto qh_storage = std::make_unique<qhT>();
  qhT* qh = qh_storage.get();
  qh_zero(qh, sink.file());
  char flags[] = "qhull";
  const int exitcode = qh_new_qhull(qh, 6, count, points.data(), False, flags, nullptr, sink.file());
  if (exitcode == qh_ERRnone) {
    double min_distance = std::numeric_limits<double>::infinity();
    facetT* facet = nullptr;
    FORALLfacets {
      // Outward unit normal: normal·x + offset = 0 on the facet, < 0 inside.
      min_distance = std::min(min_distance, -facet->offset);
      ++result.facets;
    }
    result.status = EpsilonStatus::ok;
    result.origin_inside = min_distance > kEpsilonInsideTolerance * max_norm;
    result.epsilon = result.origin_inside ? min_distance : 0.0;
  } else {
    result.status = exitcode == qh_ERRsingular ? EpsilonStatus::degenerate : EpsilonStatus::qhull_error;
    result.message = sink.text();
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0;
  int totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return result.status;
}

}  // namespace

EpsilonStatus ferrari_canny(const ContactSet& contacts, double mu, const EpsilonOptions& options,
                            EpsilonResult& result) {
  return ferrari_canny_of<3>(contacts, mu, options, result);
}

EpsilonStatus ferrari_canny(const ContactSet4& contacts, double mu, const EpsilonOptions& options,
                            EpsilonResult& result) {
  return ferrari_canny_of<4>(contacts, mu, options, result);
}

}  // namespace fingerforge::grasp
