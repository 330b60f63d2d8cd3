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

#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "fingerforge/core/error.hpp"
#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"
#include "fingerforge/grasp/quality_input.hpp"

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

// The hold LP's settings (docs/quality.md "Hold (SPEC §11.3)"), read once by the library's own
// reader from the CLI's "hold" object, so that its errors are the CLI's ("hold.mass: …"); x_g and
// the load point may instead come per grasp, or (unset) from each grasp as the CLI derives them.
struct HoldSettings {
  grasp::QualityHoldInput input;
  bool x_g_given = false, load_point_given = false;
  const double* x_g = nullptr;          // (N, 3) per grasp, or null
  const double* load_point = nullptr;   // (N, 3) per grasp, or null
  std::optional<grasp::LoadPointIndex> points;  // the load point's candidates (hold.points)
};

struct Outputs {
  std::size_t n;
  py::array_t<std::int32_t> rank;
  py::array_t<bool> force_closure;
  py::array_t<double> d, q_fc, q_com, q_v, v, v_std, epsilon;
  py::array_t<std::int8_t> lp_status;
  py::array_t<double> f_req, q_hold;    // with hold only (size 0 otherwise)
  py::array_t<std::int8_t> hold_status;
  py::array_t<double> f_req_close;      // with hold.tip_stiffness only
  Outputs(std::size_t count, bool hold, bool close)
      : n(count), rank(count), force_closure(count), d(count), q_fc(count), q_com(count), q_v(count), v(count),
        v_std(count), epsilon(count), lp_status(count), f_req(hold ? count : 0), q_hold(hold ? count : 0),
        hold_status(hold ? count : 0), f_req_close(close ? count : 0) {}
};

// Raw pointers into the outputs, taken with the GIL held and written without it.
struct OutPtr {
  std::int32_t* rank;
  bool* force_closure;
  double *d, *q_fc, *q_com, *q_v, *v, *v_std, *epsilon;
  std::int8_t* lp_status;
  double *f_req, *q_hold;
  std::int8_t* hold_status;
  double* f_req_close;
};

// F_req and Q_hold of one grasp, as `fingerforge quality` computes them with "hold".
template <int N>
void hold_of(const grasp::QualityModel& model, const HoldSettings& hs, const grasp::ContactSetOf<N>& contacts,
             std::size_t i, grasp::HoldSolver& solver, const OutPtr& o) {
  grasp::QualityInput in;
  in.settings = model.settings();
  in.contacts.assign(contacts.begin(), contacts.end());
  grasp::QualityHoldInput h = hs.input;
  if (hs.x_g) {
    const Vec3 x(hs.x_g[3 * i], hs.x_g[3 * i + 1], hs.x_g[3 * i + 2]);
    if (!(x.norm() > 0.0)) throw InputError("hold.x_g: zero-length vector (expected a non-zero direction)");
    h.x_g = x.normalized();
  } else if (!hs.x_g_given) {
    Vec3 sum = Vec3::Zero();
    for (int c = 0; c < N; ++c) {
      if (h.fingers[static_cast<std::size_t>(c)] == 1) sum += contacts[static_cast<std::size_t>(c)].n_O.normalized();
    }
    if (!(sum.norm() > 1e-9)) {
      throw InputError("hold.x_g: missing, and finger 1's contact normals give no direction (add \"x_g\")");
    }
    h.x_g = sum.normalized();
  }
  if (hs.load_point) {
    h.load_point_O = Vec3(hs.load_point[3 * i], hs.load_point[3 * i + 1], hs.load_point[3 * i + 2]);
  } else if (!hs.load_point_given && hs.points) {
    if constexpr (N == 3) {
      h.load_point_O = hs.points->farthest({contacts[0].p_O, contacts[1].p_O, contacts[2].p_O}).p_O;
    } else {
      h.load_point_O = hs.points->farthest_of_four({contacts[0].p_O, contacts[1].p_O, contacts[2].p_O, contacts[3].p_O}).p_O;
    }
  }
  in.hold = h;
  grasp::HoldResult r;
  const grasp::HoldRequest request = grasp::make_hold_request(in);
  const grasp::LpStatus status = solver.solve(request, r);
  const bool solved = status == grasp::LpStatus::optimal;
  // The CLI prints null unless solved; an array keeps infeasible's ∞ (no force holds) apart
  // from numerical trouble's NaN.
  o.f_req[i] = solved ? r.f_req : status == grasp::LpStatus::infeasible ? r.f_req : kNaN;
  o.q_hold[i] = solved ? grasp::q_hold(r.f_req, h.grip_force) : 0.0;
  o.hold_status[i] = static_cast<std::int8_t>(status);
  if (h.tip_stiffness) {  // the close's split: the CLI's hold.close.f_req
    grasp::CloseHoldResult c;
    const grasp::LpStatus cs = grasp::hold_after_close(solver, request, *h.tip_stiffness, c);
    o.f_req_close[i] = cs == grasp::LpStatus::optimal || cs == grasp::LpStatus::infeasible ? c.hold.f_req : kNaN;
  }
}

template <int N>
void run(const grasp::QualityModel& model, grasp::LpBackend backend, const double* p, const double* nrm,
         std::size_t count, bool with_epsilon, const HoldSettings* hold, int threads, const OutPtr& o,
         SignalPoll& poll) {
  tbb::enumerable_thread_specific<grasp::QualityWorkspace> workspaces([backend] { return grasp::QualityWorkspace(backend); });
  tbb::enumerable_thread_specific<std::unique_ptr<grasp::HoldSolver>> hold_solvers(
      [backend] { return grasp::make_hold_solver(backend); });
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
          if (hold) hold_of<N>(model, *hold, req.contacts, i, *hold_solvers.local(), o);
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

// Reads the CLI's "hold" object (without "points", which come as an array) with the library's
// reader: a quality input of one dummy grasp, with x_g and load_point filled in when they are
// not given, so that nothing about the dummy grasp is derived or refused.
grasp::QualityHoldInput read_hold(double mu, int nc, const std::string& hold_json, bool& x_g_given,
                                  bool& load_point_given) {
  nlohmann::json hold = nlohmann::json::parse(hold_json);
  x_g_given = hold.contains("x_g");
  load_point_given = hold.contains("load_point");
  if (!x_g_given) hold["x_g"] = {1, 0, 0};
  if (!load_point_given) hold["load_point"] = {0, 0, 0};
  nlohmann::json doc{{"mu", mu}, {"hold", hold}, {"contacts", nlohmann::json::array()}};
  for (int c = 0; c < nc; ++c) doc["contacts"].push_back({{"p", {c, 0, 0}}, {"n", {1, 0, 0}}});
  return *grasp::parse_quality_input(doc.dump(), "hold").hold;
}

py::dict quality(const In& points, const In& normals, double mu, std::optional<std::vector<double>> bbox,
                 std::optional<double> d_f_max, int cone_edges, std::optional<double> torque_scale, bool epsilon,
                 const std::string& lp, int threads, std::optional<std::string> hold_json,
                 std::optional<In> hold_points, std::optional<In> hold_x_g, std::optional<In> hold_load_point) {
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
  std::optional<HoldSettings> hold;
  if (hold_json) {
    hold.emplace();
    hold->input = read_hold(mu, nc, *hold_json, hold->x_g_given, hold->load_point_given);
    auto per_grasp = [&](const std::optional<In>& a, const char* field) -> const double* {
      if (!a) return nullptr;
      if (a->ndim() != 2 || a->shape(0) != points.shape(0) || a->shape(1) != 3) {
        throw InputError(std::string(field) + ": expected [x, y, z] or an array of shape (N, 3), found " +
                         shape_text(*a));
      }
      return a->data();
    };
    hold->x_g = per_grasp(hold_x_g, "hold.x_g");
    hold->load_point = per_grasp(hold_load_point, "hold.load_point");
    if (hold_points) {
      if (hold_points->ndim() != 2 || hold_points->shape(1) != 3) {
        throw InputError("hold.points: expected an array of shape (M, 3), found " + shape_text(*hold_points));
      }
      std::vector<Vec3> pts(static_cast<std::size_t>(hold_points->shape(0)));
      for (std::size_t k = 0; k < pts.size(); ++k) {
        pts[k] = Vec3(hold_points->at(k, 0), hold_points->at(k, 1), hold_points->at(k, 2));
      }
      if (!pts.empty()) hold->points.emplace(pts);  // InputError for a non-finite point
    }
  }
  Outputs out(count, hold.has_value(), hold && hold->input.tip_stiffness.has_value());
  const OutPtr o{out.rank.mutable_data(),  out.force_closure.mutable_data(), out.d.mutable_data(),
                 out.q_fc.mutable_data(),  out.q_com.mutable_data(),         out.q_v.mutable_data(),
                 out.v.mutable_data(),     out.v_std.mutable_data(),         out.epsilon.mutable_data(),
                 out.lp_status.mutable_data(), out.f_req.mutable_data(),     out.q_hold.mutable_data(),
                 out.hold_status.mutable_data(), out.f_req_close.mutable_data()};
  SignalPoll poll;
  {
    py::gil_scoped_release release;
    const HoldSettings* hs = hold ? &*hold : nullptr;
    if (nc == 3) {
      run<3>(model, *backend, points.data(), normals.data(), count, epsilon, hs, threads, o, poll);
    } else {
      run<4>(model, *backend, points.data(), normals.data(), count, epsilon, hs, threads, o, poll);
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
  if (hold) {
    d["f_req"] = out.f_req;
    d["q_hold"] = out.q_hold;
    d["hold_status"] = out.hold_status;
    if (hold->input.tip_stiffness) d["f_req_close"] = out.f_req_close;
  }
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
        py::arg("threads") = 0, py::arg("hold_json") = py::none(), py::arg("hold_points") = py::none(),
        py::arg("hold_x_g") = py::none(), py::arg("hold_load_point") = py::none());
}

}  // namespace fingerforge::py_bindings
