#include "tools/dbn/paper.hpp"

#include <stdexcept>

namespace taskrec::tools {

std::vector<PaperExperiment> paper_experiments() {
  return {
      {"prepare_tea_1", "Prepare Tea I",
       {"take cup", "release cup", "take boiler", "pour boiler", "release boiler", "take sugar_box",
        "release sugar_box", "take tea_box", "release tea_box"}},
      {"prepare_tea_2", "Prepare Tea II",
       {"take cup", "release cup", "take tea_box", "release tea_box", "take boiler", "pour boiler",
        "release boiler", "take sugar_box", "release sugar_box"}},
      {"prepare_food", "Prepare Food (unknown object at the knife step)",
       {"take cutting_board", "release cutting_board", "take cup", "release cup", "take apple", "release apple",
        "take unknown", "cut knife", "release knife"}},
  };
}

std::string paper_labels_missing(const dbn::TaskModel& m) {
  for (const PaperExperiment& ex : paper_experiments()) {
    for (const std::string& step : ex.steps) {
      const std::size_t space = step.find(' ');
      const std::string a = step.substr(0, space), o = step.substr(space + 1);
      if (io::find_name(m.action_names, a) < 0)
        return "the model has no action `" + a + "`, which the paper's " + ex.name + " observes";
      if (o != "unknown" && io::find_name(m.object_names, o) < 0)
        return "the model has no object `" + o + "`, which the paper's " + ex.name + " observes";
    }
  }
  return {};
}

PaperRun run_paper_experiment(const io::ModelConfig& config, const PaperExperiment& ex, dbn::Engine engine) {
  const dbn::TaskModel& m = config.model;
  dbn::RecognizerOptions options = config.recognition;
  options.engine = engine;
  dbn::TaskRecognizer rec(m, options);
  PaperRun run{ex.name, engine, {}};
  dbn::Evidence e;
  for (const std::string& step : ex.steps) {
    e.reset(m.objects(), m.actions());
    const std::size_t space = step.find(' ');
    const std::string a = step.substr(0, space), o = step.substr(space + 1);
    const long action = io::find_name(m.action_names, a);
    if (action < 0) throw std::runtime_error("paper experiment: unknown action " + a);
    e.set_action(action);
    if (o == "unknown") {
      // The paper's unknown object: every one of its ten classes at 10 %.
      for (std::size_t k = 1; k < m.objects(); ++k) e.object[k] = 1.0 / static_cast<double>(m.objects() - 1);
    } else {
      const long object = io::find_name(m.object_names, o);
      if (object < 0) throw std::runtime_error("paper experiment: unknown object " + o);
      e.set_object(object);
    }
    const dbn::StepReport r = rec.observe(e);
    if (!r.accepted) throw std::runtime_error("paper experiment: step `" + step + "` was not accepted");
    PaperSlice slice;
    slice.t = r.t;
    slice.observed = step;
    const auto& f = rec.filter();
    slice.task.assign(f.task_belief().begin(), f.task_belief().end());
    slice.next.assign(f.predicted_subtasks().begin(), f.predicted_subtasks().end());
    double sum = 0.0;
    for (std::size_t k = 0; k < m.objects(); ++k) sum += e.object[k];
    for (std::size_t k = 0; k < m.objects(); ++k) slice.objects_before.push_back(e.object[k] / sum);
    slice.objects_after = rec.corrected_objects();
    slice.corrected_object = r.corrected_object.label;
    slice.corrected_object_p = r.corrected_object.p;
    run.slices.push_back(std::move(slice));
  }
  return run;
}

}  // namespace taskrec::tools
