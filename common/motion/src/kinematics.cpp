#include "interpose/motion/kinematics.h"

#include <cmath>

namespace interpose::motion {

LocalPose rest_local_pose(const Skeleton& skeleton) {
  LocalPose local(skeleton.segment_count());
  for (std::size_t i = 1; i < skeleton.segment_count(); ++i) local.translations[i] = skeleton.rest_translation(i);
  return local;
}

void to_local(const Skeleton& skeleton, PoseConstView absolute, LocalPose& local) {
  const std::size_t n = skeleton.segment_count();
  local.rotations.resize(n);
  local.translations.resize(n);
  local.rotations[0] = absolute.orientation(0);
  local.translations[0] = absolute.position(0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto parent = static_cast<std::size_t>(skeleton.segment(i).parent);
    const Quat parent_inverse = glm::conjugate(absolute.orientation(parent));
    local.rotations[i] = normalize_or_identity(parent_inverse * absolute.orientation(i));
    local.translations[i] = parent_inverse * (absolute.position(i) - absolute.position(parent));
  }
}

void to_absolute(const Skeleton& skeleton, const LocalPose& local, PoseView absolute) {
  const std::size_t n = skeleton.segment_count();
  absolute.set_orientation(0, normalize_or_identity(local.rotations[0]));
  absolute.set_position(0, local.translations[0]);
  for (std::size_t i = 1; i < n; ++i) {
    const auto parent = static_cast<std::size_t>(skeleton.segment(i).parent);
    const Quat parent_rotation = absolute.orientation(parent);
    absolute.set_orientation(i, normalize_or_identity(parent_rotation * local.rotations[i]));
    absolute.set_position(i, absolute.position(parent) + parent_rotation * local.translations[i]);
  }
}

JobStatus LimbLengthJob::Validate() const {
  if (skeleton == nullptr) return JobStatus::Fail("LimbLengthJob: skeleton is null");
  if (pose.data == nullptr) return JobStatus::Fail("LimbLengthJob: pose data is null");
  if (pose.segment_count != skeleton->segment_count())
    return JobStatus::Fail("LimbLengthJob: pose segment count differs from the skeleton's");
  for (std::size_t i = 0; i < pose.segment_count; ++i) {
    if (!is_finite(pose.position(i))) return JobStatus::Fail("LimbLengthJob: pose has a non-finite position");
    if (!is_unit(pose.orientation(i))) return JobStatus::Fail("LimbLengthJob: pose has a non-unit orientation");
  }
  return JobStatus::Ok();
}

JobStatus LimbLengthJob::Run() const {
  if (const JobStatus status = Validate(); !status) return status;
  const std::size_t n = pose.segment_count;
  // Leaves to root: turn each position into its local translation (parent
  // frame) while the parent's position is still the original one.
  for (std::size_t i = n; i-- > 1;) {
    const auto parent = static_cast<std::size_t>(skeleton->segment(i).parent);
    const Quat parent_inverse = glm::conjugate(pose.orientation(parent));
    pose.set_position(i, parent_inverse * (pose.position(i) - pose.position(parent)));
  }
  // Root to leaves: constrain each translation to its link, rebuild positions.
  for (std::size_t i = 1; i < n; ++i) {
    const SegmentDef& segment = skeleton->segment(i);
    const auto parent = static_cast<std::size_t>(segment.parent);
    Vec3 translation = segment.attach;
    if (segment.link == LinkKind::kLine) {
      const Vec3 from_attach = pose.position(i) - segment.attach;
      const float length = glm::length(from_attach);
      const Vec3 direction = length > 1e-9f ? from_attach / length : segment.rest_direction;
      translation = segment.attach + segment.length * direction;
    }
    pose.set_position(i, pose.position(parent) + pose.orientation(parent) * translation);
  }
  return JobStatus::Ok();
}

}  // namespace interpose::motion
