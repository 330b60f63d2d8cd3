// libFuzzer target: the `fingerforge quality` input (parse_quality_input), then what the
// command does with it: the model (which validates the settings) and one evaluation with ε.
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
    grasp::QualityRequest request;
    request.contacts = in.contacts;
    request.with_epsilon = true;
    grasp::QualityResult result;
    (void)grasp::evaluate(model, workspace, request, result);
    if (result.rank() < 0 || result.rank() > 6) fuzz::violation("rank outside 0…6");
  });
  return 0;
}
