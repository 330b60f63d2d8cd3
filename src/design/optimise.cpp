// The design optimiser (issue 17 §3): NLopt over the continuous design parameters.
#include "fingerforge/design/optimise.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <nlopt.hpp>
#include <stdexcept>
#include <tuple>

namespace fingerforge {

namespace {

ContinuousParameter parameter_of(const std::string& name, std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return ContinuousParameter{name, values.front(), values.back(), smallest_step(values), values};
}

// A proposed value as a design's: the nearest of the job's values (on_steps; ties to the lower),
// else to kDesignResolution within the range.
double rounded(double x, const ContinuousParameter& p, bool on_steps) {
  if (on_steps) {
    const auto it = std::lower_bound(p.values.begin(), p.values.end(), x);
    if (it == p.values.begin()) return p.values.front();
    if (it == p.values.end()) return p.values.back();
    return *it - x < x - *(it - 1) ? *it : *(it - 1);
  }
  return std::clamp(std::round(x / kDesignResolution) * kDesignResolution, p.lo, p.hi);
}

nlopt::algorithm global_algorithm(const std::string& name) {
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "esch") return nlopt::GN_ESCH;
  return nlopt::GN_DIRECT_L;
}

// The key of a design among those evaluated: its parameters exactly (they are rounded already).
using DesignKey = std::tuple<int, double, double, double, double>;
DesignKey key_of(const Design& d) { return {d.tips_1, d.d_f, d.offset, d.tip_depth, d.d_1}; }

// One tip count's search: the objective NLopt calls, with its budget of new designs.
class CountSearch {
 public:
  CountSearch(const FingerSettings& finger, int tips_1, bool on_steps,
              const std::function<DesignScore(const Design&)>& evaluate, OptimiserTrace& trace,
              std::map<DesignKey, double>& seen)
      : finger_(finger), tips_1_(tips_1), on_steps_(on_steps), params_(continuous_parameters(finger, tips_1)), evaluate_(evaluate),
        trace_(trace), seen_(seen) {}

  [[nodiscard]] const std::vector<ContinuousParameter>& params() const { return params_; }

  Design design_of(const double* x) const {
    Design d;
    d.tips_1 = tips_1_;
    d.d_f = finger_.d_f.front();
    d.offset = finger_.offset.front();
    d.tip_depth = finger_.tip_depth.front();
    bool d_1_set = false;
    for (std::size_t i = 0; i < params_.size(); ++i) {
      const double v = rounded(x[i], params_[i], on_steps_);
      if (params_[i].name == "d_f") d.d_f = v;
      if (params_[i].name == "offset") d.offset = v;
      if (params_[i].name == "tip_depth") d.tip_depth = v;
      if (params_[i].name == "d_1") {
        d.d_1 = v;
        d_1_set = true;
      }
    }
    if (tips_1_ == 2 && !d_1_set) d.d_1 = finger_.d_1.values.empty() ? d.d_f : finger_.d_1.front();
    if (tips_1_ != 2) d.d_1 = 0.0;
    return d;
  }

  // Runs `algorithm` from x (in place: its best) with at most `budget` new designs.
  void run(nlopt::algorithm algorithm, std::vector<double>& x, std::size_t budget, const std::string& stage,
           bool polish) {
    if (budget == 0) return;
    const unsigned n = static_cast<unsigned>(params_.size());
    nlopt::opt opt(algorithm, n);
    std::vector<double> lo, hi, step, xtol;
    for (const ContinuousParameter& p : params_) {
      lo.push_back(p.lo);
      hi.push_back(p.hi);
      step.push_back(std::min(p.step, p.hi - p.lo));
      // Below a design's resolution every proposal is the same design: converged.
      xtol.push_back(on_steps_ ? p.step / 4.0 : kDesignResolution / 2.0);
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    if (polish) {
      opt.set_initial_step(step);
      opt.set_xtol_abs(xtol);
    }
    // Repeats of a rounded design cost nothing but must not loop for ever.
    opt.set_maxeval(static_cast<int>(std::min<std::size_t>(50 * budget + 100, 1u << 30)));
    stage_ = stage;
    budget_ = budget;
    fresh_ = 0;
    opt_ = &opt;
    best_x_ = x;
    best_ = -std::numeric_limits<double>::infinity();
    opt.set_max_objective(&CountSearch::call, this);
    double f = 0.0;
    std::vector<double> start = x;
    try {
      opt.optimize(start, f);
    } catch (const nlopt::forced_stop&) {
      // the budget ran out (or the objective failed: rethrown below)
    } catch (const nlopt::roundoff_limited&) {
      trace_.notes.push_back(stage + " (tips_1 " + std::to_string(tips_1_) + "): stopped by round-off");
    } catch (const std::exception& e) {
      if (!error_) trace_.notes.push_back(stage + " (tips_1 " + std::to_string(tips_1_) + "): " + e.what());
    }
    opt_ = nullptr;
    if (error_) std::rethrow_exception(error_);
    x = best_x_;
  }

 private:
  static double call(unsigned n, const double* x, double* /*grad*/, void* data) {
    auto& self = *static_cast<CountSearch*>(data);
    return self.value(n, x);
  }

  double value(unsigned n, const double* x) {
    ++trace_.requests;
    const Design d = design_of(x);
    double v = 0.0;
    const auto it = seen_.find(key_of(d));
    if (it != seen_.end()) {
      v = it->second;
    } else if (fresh_ >= budget_ || error_) {
      opt_->force_stop();
      return best_;
    } else {
      try {
        const DesignScore s = evaluate_(d);
        v = objective_of(s);
        seen_.emplace(key_of(d), v);
        trace_.evaluations.push_back({d, v, s, stage_});
        ++fresh_;
      } catch (...) {
        error_ = std::current_exception();
        opt_->force_stop();
        return best_;
      }
    }
    if (v > best_) {
      best_ = v;
      best_x_.assign(x, x + n);
      for (std::size_t i = 0; i < n; ++i) best_x_[i] = rounded(x[i], params_[i], on_steps_);
    }
    if (fresh_ >= budget_) opt_->force_stop();
    return v;
  }

  const FingerSettings& finger_;
  int tips_1_;
  bool on_steps_;
  std::vector<ContinuousParameter> params_;
  const std::function<DesignScore(const Design&)>& evaluate_;
  OptimiserTrace& trace_;
  std::map<DesignKey, double>& seen_;
  nlopt::opt* opt_ = nullptr;
  std::string stage_;
  std::size_t budget_ = 0, fresh_ = 0;
  std::vector<double> best_x_;
  double best_ = 0.0;
  std::exception_ptr error_;
};

}  // namespace

double objective_of(const DesignScore& s) {
  if (s.feasible_for_set) return s.score;
  if (s.parts == 0) return -1.0;
  return (static_cast<double>(s.feasible_parts) + s.progress) / static_cast<double>(s.parts) - 1.0;
}

double checks_progress(const RejectionCounts& rejected, Method method, std::size_t poses) {
  const std::vector<Check> order = method_checks(method);
  if (poses == 0 || order.empty()) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) sum += static_cast<double>(i) * static_cast<double>(at(rejected, order[i]));
  return std::min(sum / (static_cast<double>(poses) * static_cast<double>(order.size())),
                  static_cast<double>(order.size() - 1) / static_cast<double>(order.size()));
}

std::vector<ContinuousParameter> continuous_parameters(const FingerSettings& finger, int tips_1) {
  std::vector<ContinuousParameter> out;
  if (finger.d_f.size() > 1) out.push_back(parameter_of("d_f", finger.d_f));
  if (finger.offset.values.size() > 1) out.push_back(parameter_of("offset", finger.offset.values));
  if (finger.tip_depth.values.size() > 1) out.push_back(parameter_of("tip_depth", finger.tip_depth.values));
  if (tips_1 == 2 && finger.d_1.values.size() > 1) out.push_back(parameter_of("d_1", finger.d_1.values));
  return out;
}

OptimiserTrace optimise_designs(const FingerSettings& finger, const OptimiserSettings& settings,
                                const std::function<DesignScore(const Design&)>& evaluate) {
  OptimiserTrace trace;
  std::map<DesignKey, double> seen;
  const std::vector<double>& counts = finger.tips_1.values;
  const auto total = static_cast<std::size_t>(settings.max_evaluations);
  for (std::size_t ci = 0; ci < counts.size(); ++ci) {
    const std::size_t share = total / counts.size() + (ci < total % counts.size() ? 1 : 0);
    CountSearch search(finger, static_cast<int>(counts[ci]), settings.effective_on_steps(), evaluate, trace, seen);
    if (search.params().empty()) {  // nothing continuous for this count (d_1 alone, fixed): one design
      std::vector<double> none;
      const Design d = search.design_of(none.data());
      if (!seen.contains(key_of(d)) && share > 0) {
        const DesignScore s = evaluate(d);
        seen.emplace(key_of(d), objective_of(s));
        trace.evaluations.push_back({d, objective_of(s), s, "global"});
      }
      continue;
    }
    const bool polish = settings.polish != "none" && share >= 4;
    const std::size_t global = polish ? (3 * share + 3) / 4 : share;
    std::vector<double> x;
    for (const ContinuousParameter& p : search.params()) x.push_back(rounded((p.lo + p.hi) / 2.0, p, settings.effective_on_steps()));
    nlopt::srand(settings.seed + ci);
    search.run(global_algorithm(settings.algorithm), x, global, "global", false);
    if (polish) {
      // BOBYQA needs two variables; a single one is polished by Nelder–Mead.
      const nlopt::algorithm local =
          settings.polish == "bobyqa" && search.params().size() >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_NELDERMEAD;
      std::size_t spent = 0;
      for (const OptimiserEvaluation& e : trace.evaluations) spent += e.design.tips_1 == static_cast<int>(counts[ci]);
      search.run(local, x, share > spent ? share - spent : 0, "polish", true);
    }
  }
  return trace;
}

const OptimiserEvaluation* best_evaluation(const OptimiserTrace& trace) {
  const OptimiserEvaluation* best = nullptr;
  auto r9 = [](double v) { return std::round(v * 1e9); };
  for (const OptimiserEvaluation& e : trace.evaluations) {
    if (!best || r9(e.objective) > r9(best->objective) ||
        (r9(e.objective) == r9(best->objective) && design_precedes(e.design, best->design))) {
      best = &e;
    }
  }
  return best;
}

}  // namespace fingerforge
