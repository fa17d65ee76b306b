// The observation lines of taskrec-dbn filter and predict (hard labels or soft-evidence JSON), each line
// parsed as the tool parses it and the accepted ones filtered by both engines: the belief must stay
// finite and normalised whatever the evidence.
#include <cmath>
#include <memory>
#include <sstream>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/model_config.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tools/common/evidence_input.hpp"

using namespace taskrec;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto config = [] {
    auto c = std::make_unique<io::ModelConfig>();
    std::string error;
    fuzz::require(io::load_model_config(fuzz::source("config/kitchen.yaml"), *c, error));
    return c;
  }();
  const dbn::TaskModel& m = config->model;
  dbn::RecognizerOptions exact = config->recognition, bk = config->recognition;
  exact.engine = dbn::Engine::kExact;
  bk.engine = dbn::Engine::kBoyenKoller;
  dbn::TaskRecognizer engines[2] = {dbn::TaskRecognizer(m, exact), dbn::TaskRecognizer(m, bk)};
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  dbn::Evidence e;
  for (std::string line; std::getline(in, line);) {
    std::string error;
    const tools::LineKind kind = tools::parse_evidence_line(m, line, e, error);
    if (kind == tools::LineKind::kError) fuzz::require(!error.empty());
    if (kind != tools::LineKind::kEvidence) continue;
    for (auto& rec : engines) {
      rec.observe(e);
      double sum = 0;
      for (double p : rec.filter().task_belief()) {
        fuzz::require(std::isfinite(p) && p >= 0);
        sum += p;
      }
      fuzz::require(std::fabs(sum - 1.0) < 1e-6);
    }
  }
  return 0;
}
