#include "hal/fake/kitchen.hpp"

namespace taskrec::hal::sim {

// Homes: along the person's side of the table; the right hand (the camera's left, -x) reaches them. No two
// objects touch (6 cm or more apart): the segmentation's 2 cm tolerance would join them into one cluster.
const std::array<ObjectSpec, kKitchenObjects> kObjects = {{
    {"cutting_board", ShapeKind::kBox, {0.20f, 0.125f, 0.01f}, {196, 154, 102}, 0.00f, 1.22f},
    {"apple", ShapeKind::kEllipsoid, {0.040f, 0.040f, 0.038f}, {186, 32, 38}, 0.30f, 1.30f},
    {"pear", ShapeKind::kEllipsoid, {0.034f, 0.034f, 0.050f}, {188, 196, 72}, 0.42f, 1.25f},
    {"knife", ShapeKind::kBox, {0.110f, 0.0125f, 0.008f}, {168, 170, 176}, -0.05f, 1.05f},
    {"cup", ShapeKind::kCylinder, {0.040f, 0.040f, 0.0475f}, {236, 234, 228}, -0.30f, 1.12f},
    {"boiler", ShapeKind::kCylinder, {0.080f, 0.080f, 0.100f}, {150, 152, 162}, -0.45f, 1.35f},
    {"sugar_box", ShapeKind::kBox, {0.055f, 0.035f, 0.085f}, {58, 92, 204}, -0.25f, 1.42f},
    {"tea_box", ShapeKind::kBox, {0.065f, 0.035f, 0.035f}, {40, 142, 62}, 0.20f, 1.45f},
    {"coffee_box", ShapeKind::kBox, {0.045f, 0.045f, 0.070f}, {112, 70, 40}, 0.45f, 1.45f},
    {"milk_container", ShapeKind::kBox, {0.035f, 0.035f, 0.100f}, {226, 232, 250}, -0.55f, 1.10f},
}};

}  // namespace taskrec::hal::sim
