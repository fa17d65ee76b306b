#include "firmware_like/actions/gesture_stage.hpp"

#include <cmath>
#include <cstring>

namespace taskrec::runtime {

actions::BodyPose to_body_pose(const hal::Skeleton& s) {
  actions::BodyPose p;
  for (std::size_t j = 0; j < hal::kJoints; ++j) {
    const hal::JointSample& q = s.joints[j];
    p.joint[j] = {q.x, q.y, q.z};
    p.tracked[j] = s.tracked && q.confidence > 0 && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
  }
  return p;
}

Status GestureStage::init(const io::GestureConfig& config) {
  count_ = 0;
  if (config.models.size() != config.names.size()) return Status::kInvalidArgument;
  const Status s = pipeline_.configure(config.models.data(), config.models.size(), config.options);
  if (s != Status::kOk) return s;
  for (std::size_t k = 0; k < config.names.size(); ++k) {
    names_[k].fill('\0');
    std::strncpy(names_[k].data(), config.names[k].c_str(), capacity::kMaxNameLength - 1);
  }
  count_ = config.models.size();
  return Status::kOk;
}

const char* GestureStage::name(int gesture) const {
  if (gesture < 0 || static_cast<std::size_t>(gesture) >= count_) return "";
  return names_[static_cast<std::size_t>(gesture)].data();
}

}  // namespace taskrec::runtime
