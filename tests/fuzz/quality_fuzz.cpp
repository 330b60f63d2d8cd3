// libFuzzer target: the `fingerforge quality` input (parse_quality_input), then what the
// command does with it: the model (which validates the settings), one evaluation with ε and,
// with a "hold" object, the hold LP (SPEC §11.3).
#include <cmath>

#include "fingerforge/grasp/hold.hpp"
#include "fingerforge/grasp/quality.hpp"
#include "fingerforge/grasp/quality_input.hpp"
#include "fuzz_target.hpp"

extern "C" int FINGERFORGE_FUZZ_ENTRY(const std::uint8_t* data, std::size_t size) {
  using namespace fingerforge;
  // Field errors name the field ("mu: …"), not the source, so only a message is required.
  fuzz::result_or_input_error("", [&] {
    const grasp::QualityInput in = grasp::parse_quality_input(fuzz::bytes(data, size), "fuzz.json");
    const grasp::QualityModel model(in.settings);
    grasp::QualityWorkspace workspace;  // one per input, so that a finding replays alone
    // Three contacts or four: the same request and result, of either count.
    auto rank_of = [&](auto request, auto result, const auto& contacts) {
      request.contacts = contacts;
      request.with_epsilon = true;
      (void)grasp::evaluate(model, workspace, request, result);
      return result.rank();
    };
    const int rank = in.contacts.size() == 3 ? rank_of(grasp::QualityRequest{}, grasp::QualityResult{}, in.three())
                                             : rank_of(grasp::QualityRequest4{}, grasp::QualityResult4{}, in.four());
    if (rank < 0 || rank > 6) fuzz::violation("rank outside 0…6");
    if (in.hold) {
      const auto solver = grasp::make_hold_solver();
      grasp::HoldResult hold;
      const grasp::LpStatus st = solver->solve(grasp::make_hold_request(in), hold);
      if (st == grasp::LpStatus::optimal && !(hold.f_req >= 0 && std::isfinite(hold.f_req))) {
        fuzz::violation("an optimal F_req that is negative or not finite");
      }
      if (st == grasp::LpStatus::infeasible && !std::isinf(hold.f_req)) fuzz::violation("an infeasible F_req that is finite");
    }
  });
  return 0;
}
