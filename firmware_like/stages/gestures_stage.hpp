#pragma once
// gestures: the skeleton through the eight gesture HMMs and the spotter (config/gestures.yaml) every frame.
// Writes the hand's history and rest, an `action` event per spotted gesture, the gesture the DBN is to
// observe (`pending`), and asks for a segmentation on a point gesture (the paper's recognition signal) and
// when a full hand rests (the check for a release the spotter missed).
#include <memory>
#include <string>
#include <vector>

#include "firmware_like/actions/gesture_stage.hpp"
#include "firmware_like/loop/hal_set.hpp"
#include "firmware_like/loop/scheduler.hpp"

namespace taskrec::loop {

class GesturesStage final : public Stage {
 public:
  // Loads the models; `model` (may be null) names the actions. false with `error` naming the file.
  bool init(const StageContext& ctx, const std::string& path, std::string& error);
  // `observe`: spotted gestures with a model action become `pending` (false without a task DBN).
  void connect(bool observe) { observe_ = observe; }
  void run(CycleData& c) override;
  // The end of the stream: the gestures still held back by the spotter; true while one was reported.
  bool flush(CycleData& c);
  // The model action of gesture `g` (-1 a control gesture or none).
  long action_of(int g) const {
    return g >= 0 && static_cast<std::size_t>(g) < action_.size() ? action_[static_cast<std::size_t>(g)] : -1;
  }
  const char* name(int g) const { return gestures_->name(g); }
  // Gesture events spotted so far, control ones included.
  std::size_t spotted() const { return spotted_; }
  void report(events::JsonWriter& w) const override {
    w.key("spotted");
    w.integer(static_cast<long long>(spotted_));
  }

 private:
  void on_gesture(CycleData& c, const actions::GestureEvent& e);

  StageContext ctx_;
  std::unique_ptr<runtime::GestureStage> gestures_;
  std::vector<long> action_;  // gesture model -> model action, -1 for control gestures
  int point_ = -1;            // the recognition signal
  bool observe_ = false;
  std::size_t spotted_ = 0;
};

}  // namespace taskrec::loop
