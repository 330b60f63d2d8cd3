// fingerforge.quality (docs/python.md "Grasp measures"): the measures of `fingerforge quality`
// for many grasps at once. The loop runs in C++ without the GIL, in parallel over oneTBB with
// one workspace per thread; every grasp writes only its own slots, and a grasp's measures do
// not depend on which thread or in which order it was solved, so the arrays are the same on
// any thread count.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <cmath>
#include <limits>
#include <mutex>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/quality.hpp"

namespace fingerforge::py_bindings {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Grasps per block between two polls of Ctrl-C: a block of 10^4 three-contact grasps takes
// well under a second; with ε (a Qhull hull, about a millisecond each) a smaller one does.
constexpr std::size_t kBlock = 8192;
constexpr std::size_t kEpsilonBlock = 256;

using In = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

struct Outputs {
  std::size_t n;
  py::array_t<std::int32_t> rank;
  py::array_t<bool> force_closure;
  py::array_t<double> d, q_fc, q_com, q_v, v, v_std, epsilon;
  py::array_t<std::int8_t> lp_status;
  explicit Outputs(std::size_t count)
      : n(count), rank(count), force_closure(count), d(count), q_fc(count), q_com(count), q_v(count), v(count),
        v_std(count), epsilon(count), lp_status(count) {}
};

// Raw pointers into the outputs, taken with the GIL held and written without it.
struct OutPtr {
  std::int32_t* rank;
  bool* force_closure;
  double *d, *q_fc, *q_com, *q_v, *v, *v_std, *epsilon;
  std::int8_t* lp_status;
};

template <int N>
void run(const grasp::QualityModel& model, grasp::LpBackend backend, const double* p, const double* nrm,
         std::size_t count, bool with_epsilon, int threads, const OutPtr& o, SignalPoll& poll) {
  tbb::enumerable_thread_specific<grasp::QualityWorkspace> workspaces([backend] { return grasp::QualityWorkspace(backend); });
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  std::mutex m;
  std::optional<std::size_t> bad;  // the first grasp (by index) the library refused
  std::string bad_message;
  const std::size_t block = with_epsilon ? kEpsilonBlock : kBlock;
  for (std::size_t b0 = 0; b0 < count; b0 += block) {
    const std::size_t b1 = std::min(count, b0 + block);
    arena.execute([&] {
      tbb::parallel_for(b0, b1, [&](std::size_t i) {
        grasp::QualityRequestOf<N> req;
        for (int c = 0; c < N; ++c) {
          const double* pc = p + (i * N + c) * 3;
          const double* nc = nrm + (i * N + c) * 3;
          req.contacts[c] = {Vec3(pc[0], pc[1], pc[2]), Vec3(nc[0], nc[1], nc[2])};
        }
        req.with_epsilon = with_epsilon;
        grasp::QualityResultOf<N> r;
        try {
          (void)grasp::evaluate(model, workspaces.local(), req, r);  // the status is returned as lp_status
        } catch (const InputError& e) {
          std::lock_guard lk(m);
          if (!bad || i < *bad) {
            bad = i;
            bad_message = e.what();
          }
          return;
        }
        const bool solved = r.lp.status == grasp::LpStatus::optimal;
        o.rank[i] = r.rank();
        o.force_closure[i] = r.force_closure();
        o.d[i] = solved ? r.lp.d : kNaN;
        o.q_fc[i] = solved ? r.q_fc : kNaN;
        o.q_com[i] = r.q_com;
        o.q_v[i] = r.q_v ? *r.q_v : kNaN;
        o.v[i] = r.v;
        o.v_std[i] = r.v_std ? *r.v_std : kNaN;
        o.epsilon[i] = r.epsilon ? r.epsilon->epsilon : kNaN;
        o.lp_status[i] = static_cast<std::int8_t>(r.lp.status);
      });
    });
    if (bad) break;
    if (poll()) return;
  }
  if (bad) throw InputError("grasp " + std::to_string(*bad) + ": " + bad_message);
}

py::dict quality(const In& points, const In& normals, double mu, std::optional<std::vector<double>> bbox,
                 std::optional<double> d_f_max, int cone_edges, std::optional<double> torque_scale, bool epsilon,
                 const std::string& lp, int threads) {
  if (points.ndim() != 3 || points.shape(2) != 3 || (points.shape(1) != 3 && points.shape(1) != 4)) {
    throw InputError("points: expected an array of shape (N, 3, 3) or (N, 4, 3), found " + shape_text(points));
  }
  if (normals.ndim() != 3 || normals.shape(0) != points.shape(0) || normals.shape(1) != points.shape(1) ||
      normals.shape(2) != 3) {
    throw InputError("normals: expected the shape of points " + shape_text(points) + ", found " + shape_text(normals));
  }
  if (threads < 0) throw InputError("threads: expected a number of threads ≥ 1 (0: all cores), found " + std::to_string(threads));
  const auto backend = grasp::parse_lp_backend(lp);
  if (!backend) throw InputError("lp: expected 'in-house' or 'clp', found '" + lp + "'");
  grasp::QualityModelSettings s;
  s.mu = mu;
  if (bbox) {
    if (bbox->size() != 2) throw InputError("bbox: expected [L_x, L_y], found " + std::to_string(bbox->size()) + " numbers");
    s.bbox = Vec2((*bbox)[0], (*bbox)[1]);
  }
  s.d_f_max = d_f_max;
  s.cone_edges = cone_edges;
  s.torque_scale = torque_scale;
  const grasp::QualityModel model(s);  // validates: InputError naming the field

  const auto count = static_cast<std::size_t>(points.shape(0));
  const int nc = static_cast<int>(points.shape(1));
  Outputs out(count);
  const OutPtr o{out.rank.mutable_data(), out.force_closure.mutable_data(), out.d.mutable_data(),
                 out.q_fc.mutable_data(),  out.q_com.mutable_data(),        out.q_v.mutable_data(),
                 out.v.mutable_data(),     out.v_std.mutable_data(),        out.epsilon.mutable_data(),
                 out.lp_status.mutable_data()};
  SignalPoll poll;
  {
    py::gil_scoped_release release;
    if (nc == 3) {
      run<3>(model, *backend, points.data(), normals.data(), count, epsilon, threads, o, poll);
    } else {
      run<4>(model, *backend, points.data(), normals.data(), count, epsilon, threads, o, poll);
    }
  }
  if (poll.has_error()) poll.rethrow();  // Ctrl-C: KeyboardInterrupt
  py::dict d;
  d["rank"] = out.rank;
  d["force_closure"] = out.force_closure;
  d["d"] = out.d;
  d["q_fc"] = out.q_fc;
  d["q_com"] = out.q_com;
  d["q_v"] = out.q_v;
  d["v"] = out.v;
  d["v_std"] = out.v_std;
  d["epsilon"] = out.epsilon;
  d["lp_status"] = out.lp_status;
  return d;
}

}  // namespace

void init_quality(py::module_& m) {
  py::list names;
  for (auto s : {grasp::LpStatus::optimal, grasp::LpStatus::infeasible, grasp::LpStatus::unbounded,
                 grasp::LpStatus::numerical_trouble}) {
    names.append(std::string(grasp::to_string(s)));
  }
  m.attr("lp_status_names") = py::tuple(names);
  m.def("quality", &quality, py::arg("points"), py::arg("normals"), py::arg("mu"), py::kw_only(),
        py::arg("bbox") = py::none(), py::arg("d_f_max") = py::none(), py::arg("cone_edges") = 8,
        py::arg("torque_scale") = py::none(), py::arg("epsilon") = false, py::arg("lp") = "in-house",
        py::arg("threads") = 0);
}

}  // namespace fingerforge::py_bindings
