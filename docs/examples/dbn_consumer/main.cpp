// dbn_consumer MODEL.yaml STEP...: loads a task model with the installed taskrec libraries, feeds the steps
// ("take cup", ...) to the task recogniser and prints the task belief after each one.
#include <cstdio>
#include <string>

#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/model_config.hpp"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: dbn_consumer MODEL.yaml \"ACTION OBJECT\"...\n");
    return 2;
  }
  taskrec::io::ModelConfig config;
  std::string error;
  if (!taskrec::io::load_model_config(argv[1], config, error)) {
    std::fprintf(stderr, "dbn_consumer: %s\n", error.c_str());
    return 2;
  }
  const taskrec::dbn::TaskModel& model = config.model;
  taskrec::dbn::TaskRecognizer recognizer(model, config.recognition);
  for (int k = 2; k < argc; ++k) {
    long action = -1, object = -1;
    if (!taskrec::io::parse_step_labels(model, argv[k], action, object, error)) {
      std::fprintf(stderr, "dbn_consumer: step %d `%s`: %s\n", k - 1, argv[k], error.c_str());
      return 2;
    }
    taskrec::dbn::Evidence e;
    e.reset(model.objects(), model.actions());
    e.set_action(action);
    e.set_object(object);
    const taskrec::dbn::StepReport r = recognizer.observe(e);
    std::printf("%s:", argv[k]);
    const auto tasks = recognizer.filter().task_belief();
    for (std::size_t i = 0; i < tasks.size(); ++i) std::printf(" %s=%.4f", model.task_names[i].c_str(), tasks[i]);
    std::printf(" recognized=%s\n", r.recognized >= 0 ? model.task_names[static_cast<std::size_t>(r.recognized)].c_str() : "none");
  }
  return 0;
}
