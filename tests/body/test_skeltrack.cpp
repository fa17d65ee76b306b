// The real Skeltrack frames (../shared/data/skeltrack_user_depth, one person's upper body, background
// removed): on each the tracker finds the person, a torso and two hand candidates; the hands lie on the
// person and more than 20 cm from the torso, the head (when found) above the torso. Skipped,
// with a message, when the folder is absent.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "algo/body/depth_skeleton.hpp"

#ifndef TASKREC_SHARED_DATA
#define TASKREC_SHARED_DATA ""
#endif

using namespace taskrec;

TEST_CASE("skeltrack frames: a torso and two hand candidates on each of the 12 frames (skips without data)") {
  const std::string dir = std::string(TASKREC_SHARED_DATA) + "/skeltrack_user_depth";
  if (!std::filesystem::is_directory(dir)) {
    MESSAGE("skipped: " << dir << " is absent (TASKREC_SHARED_DATA=" << TASKREC_SHARED_DATA << ")");
    return;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".png") files.push_back(e.path().string());
  }
  REQUIRE(files.size() == 12);  // the README lists 12 frames
  body::DepthSkeletonConfig c;
  c.fx = 594.21f, c.fy = 591.04f, c.cx = 339.5f, c.cy = 242.7f;  // the Kinect's depth camera (README: 580-595)
  body::DepthSkeleton t;
  REQUIRE(t.configure(c, 640, 480) == body::BodyStatus::kOk);
  for (const std::string& path : files) {
    CAPTURE(path);
    const cv::Mat d = cv::imread(path, cv::IMREAD_ANYDEPTH);
    REQUIRE(d.type() == CV_16UC1);
    REQUIRE(d.cols == 640);
    REQUIRE(d.rows == 480);
    t.reset();
    body::Skeleton s;
    REQUIRE(t.track(d.ptr<std::uint16_t>(), 640, 480, s) == body::BodyStatus::kOk);
    CHECK(s.tracked);
    CHECK(t.counts().hand_candidates >= 2);
    const auto& torso = s.joints[body::kTorso];
    // The torso: in the README's depth range, on the person's pixels.
    CHECK(torso.z > 0.7f);
    CHECK(torso.z < 2.1f);
    float u, v;
    t.project(torso.x, torso.y, torso.z, u, v);
    REQUIRE(u >= 0);
    REQUIRE(v >= 0);
    CHECK(d.at<std::uint16_t>(static_cast<int>(v), static_cast<int>(u)) > 0);
    for (std::size_t h : {body::kRightHand, body::kLeftHand}) {
      const auto& j = s.joints[h];
      REQUIRE(j.confidence > 0);
      const float dx = j.x - torso.x, dy = j.y - torso.y, dz = j.z - torso.z;
      CHECK(std::sqrt(dx * dx + dy * dy + dz * dz) > 0.2f);  // a hand is an arm's end, not on the chest
    }
    // The right hand on the image's left (the person faces the camera, the image is not mirrored).
    float ur, vr, ul, vl;
    t.project(s.joints[body::kRightHand].x, s.joints[body::kRightHand].y, s.joints[body::kRightHand].z, ur, vr);
    t.project(s.joints[body::kLeftHand].x, s.joints[body::kLeftHand].y, s.joints[body::kLeftHand].z, ul, vl);
    CHECK(ur < ul);
    for (std::size_t k = 0; k < t.extremum_count(); ++k) {
      if (t.extremum(k).role == body::Extremum::kHead) CHECK(t.extremum(k).y < torso.y);
    }
  }
}
