// Correction by the prediction (paper III-C.2) and the recogniser's segmentation rule, by hand.
#include <doctest/doctest.h>

#include "algo/dbn/correction.hpp"
#include "algo/dbn/recognizer.hpp"
#include "firmware_like/io/model_config.hpp"

using namespace taskrec;
using namespace taskrec::dbn;
using doctest::Approx;

namespace {
// Objects {none, x, y}, actions {none, a, b}; subtasks nothing, (a x), (b x), (a y).
TaskModel vocabulary() {
  TaskModel m;
  m.task_names = {"t"};
  m.object_names = {"none", "x", "y"};
  m.action_names = {"none", "a", "b"};
  m.subtask_action = {0, 1, 2, 1};
  m.subtask_object = {0, 1, 1, 2};
  m.nothing = 0;
  return m;
}
}  // namespace

TEST_CASE("correction: coefficient = summed predicted probability of the label's subtasks, times the evidence") {
  const TaskModel m = vocabulary();
  const std::vector<double> predicted = {0.1, 0.5, 0.2, 0.2};  // coefficients: none .1, x .7, y .2
  const double objects[3] = {0.0, 0.3, 0.7};
  double out[3];
  Corrected c = correct(m, Channel::kObject, predicted, objects, 0.0, out);
  // [0, .7 * .3, .2 * .7] = [0, .21, .14]
  CHECK(c.label == 1);
  CHECK(c.p == Approx(0.21 / 0.35));
  CHECK(out[2] == Approx(0.14 / 0.35));
  // A floor of .25 lifts y's coefficient: [0, .21, .175].
  c = correct(m, Channel::kObject, predicted, objects, 0.25, out);
  CHECK(c.p == Approx(0.21 / 0.385));
  // A label the prediction gives nothing but the classifier is sure of is kept by the floor.
  const std::vector<double> never_y = {0.1, 0.5, 0.4, 0.0};
  const double sure_y[3] = {0.0, 0.0, 1.0};
  CHECK(correct(m, Channel::kObject, never_y, sure_y, 0.01).label == 2);
  CHECK(correct(m, Channel::kObject, never_y, sure_y, 0.0).label == -1);  // without the floor, nothing is left
  // Actions: coefficients none .1, a .7, b .2; uniform evidence picks the prediction's favourite.
  const double uniform[3] = {1.0, 1.0, 1.0};
  c = correct(m, Channel::kAction, predicted, uniform, 0.0);
  CHECK(c.label == 1);
  CHECK(c.p == Approx(0.7));
}

TEST_CASE("recognizer: the segmentation rule, the slice count and the recognition threshold") {
  io::ModelConfig cfg;
  std::string error;
  REQUIRE(io::load_model_config(std::string(TASKREC_SOURCE_DIR) + "/config/kitchen.yaml", cfg, error));
  const TaskModel& m = cfg.model;
  TaskRecognizer rec(m, cfg.recognition);
  auto hard = [&](const char* a, const char* o) {
    Evidence e;
    e.reset(m.objects(), m.actions());
    e.set_action(io::find_name(m.action_names, a));
    e.set_object(std::string(o) == "unknown" ? -1 : io::find_name(m.object_names, o));
    return e;
  };
  StepReport r = rec.observe(hard("take", "cup"));
  CHECK(r.accepted);
  CHECK(r.t == 1);
  CHECK(r.recognized == -1);  // tea and coffee at one half each
  r = rec.observe(hard("take", "cup"));
  CHECK_FALSE(r.accepted);  // the same pair again is no new slice
  CHECK(r.t == 1);
  CHECK(rec.filter().slices() == 1);
  // Soft evidence with the same top labels is the same pair too.
  Evidence soft = hard("take", "cup");
  soft.object[io::find_name(m.object_names, "boiler")] = 0.4;
  CHECK_FALSE(rec.observe(soft).accepted);
  CHECK(rec.observe(hard("release", "cup")).t == 2);
  CHECK(rec.observe(hard("take", "unknown")).accepted);
  CHECK_FALSE(rec.observe(hard("take", "unknown")).accepted);  // unknown twice is the same pair
  r = rec.observe(hard("release", "tea_box"));
  CHECK(r.accepted);
  CHECK(r.t == 4);
  CHECK(m.task_names[static_cast<std::size_t>(r.recognized)] == "prepare_tea");
  CHECK(rec.filter().task_belief()[static_cast<std::size_t>(r.recognized)] > cfg.recognition.recognized_threshold);
  Evidence nan = hard("take", "cup");
  nan.action[1] = -1.0;
  r = rec.observe(nan);
  CHECK(r.status == Status::kInvalidArgument);
  CHECK_FALSE(r.accepted);
  CHECK(rec.filter().slices() == 4);
}
