#include "interpose/motion/tracker_figure.h"

#include <cstdlib>

namespace interpose::motion {

const Skeleton& tracker_figure() {
  using namespace tracker;
  static const Skeleton figure = [] {
    const Vec3 down(0.0f, -1.0f, 0.0f);
    const Vec3 up(0.0f, 1.0f, 0.0f);
    std::vector<SegmentDef> segments = {
        {"hips", -1, LinkKind::kRigid, Vec3(0.0f), 0.0f, down},
        // Torso: line from the waist point (hips origin) up to the chest origin.
        {"chest", static_cast<int>(kHips), LinkKind::kLine, Vec3(0.0f), kTorsoLength, up},
        // Upper arms: lines from the shoulder points on the chest to the elbows.
        {"left_lower_arm", static_cast<int>(kChest), LinkKind::kLine, Vec3(kShoulderHalfWidth, kShoulderHeight, 0.0f),
         kUpperArmLength, down},
        {"right_lower_arm", static_cast<int>(kChest), LinkKind::kLine,
         Vec3(-kShoulderHalfWidth, kShoulderHeight, 0.0f), kUpperArmLength, down},
        // Thighs: lines from the hip points to the knees.
        {"left_lower_leg", static_cast<int>(kHips), LinkKind::kLine, Vec3(kHipHalfWidth, 0.0f, 0.0f), kThighLength,
         down},
        {"right_lower_leg", static_cast<int>(kHips), LinkKind::kLine, Vec3(-kHipHalfWidth, 0.0f, 0.0f), kThighLength,
         down},
    };
    std::vector<SiteDef> sites = {
        {"left_hand", static_cast<int>(kLeftLowerArm), Vec3(0.0f, -kLowerArmLength, 0.0f)},
        {"right_hand", static_cast<int>(kRightLowerArm), Vec3(0.0f, -kLowerArmLength, 0.0f)},
        {"left_foot", static_cast<int>(kLeftLowerLeg), Vec3(0.0f, -kShinLength, 0.0f)},
        {"right_foot", static_cast<int>(kRightLowerLeg), Vec3(0.0f, -kShinLength, 0.0f)},
        {"head", static_cast<int>(kChest), Vec3(0.0f, 0.45f, 0.0f)},
    };
    std::string error;
    auto skeleton = Skeleton::Create(std::move(segments), std::move(sites), &error);
    if (!skeleton) std::abort();  // a static definition; covered by tests
    return std::move(*skeleton);
  }();
  return figure;
}

}  // namespace interpose::motion
