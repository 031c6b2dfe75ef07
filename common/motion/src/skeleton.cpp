#include "interpose/motion/skeleton.h"

#include <cmath>
#include <unordered_set>

namespace interpose::motion {

bool operator==(const SegmentDef& a, const SegmentDef& b) {
  return a.name == b.name && a.parent == b.parent && a.link == b.link && a.attach == b.attach &&
         a.length == b.length && a.rest_direction == b.rest_direction;
}
bool operator==(const SiteDef& a, const SiteDef& b) {
  return a.name == b.name && a.segment == b.segment && a.offset == b.offset;
}

std::optional<Skeleton> Skeleton::Create(std::vector<SegmentDef> segments, std::vector<SiteDef> sites,
                                         std::string* error) {
  auto fail = [&](std::string why) -> std::optional<Skeleton> {
    if (error) *error = "skeleton: " + std::move(why);
    return std::nullopt;
  };
  if (segments.empty()) return fail("no segments");
  if (segments.size() > 4096) return fail("too many segments (" + std::to_string(segments.size()) + " > 4096)");
  std::unordered_set<std::string> names;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const SegmentDef& s = segments[i];
    const std::string where = "segment " + std::to_string(i) + " '" + s.name + "': ";
    if (s.name.empty()) return fail("segment " + std::to_string(i) + " has an empty name");
    if (!names.insert(s.name).second) return fail(where + "duplicate name");
    if (i == 0 && s.parent != -1) return fail(where + "segment 0 must be the root (parent -1)");
    if (i > 0 && (s.parent < 0 || static_cast<std::size_t>(s.parent) >= i))
      return fail(where + "parent " + std::to_string(s.parent) + " must be an earlier segment");
    if (!is_finite(s.attach)) return fail(where + "attach is not finite");
    if (s.link == LinkKind::kLine) {
      if (!(s.length > 0.0f) || !std::isfinite(s.length)) return fail(where + "line length must be finite and > 0");
      const float n = glm::length(s.rest_direction);
      if (!std::isfinite(n) || std::fabs(n - 1.0f) > 1e-4f) return fail(where + "rest_direction must be unit");
    } else if (s.link != LinkKind::kRigid) {
      return fail(where + "unknown link kind");
    }
  }
  std::unordered_set<std::string> site_names;
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const SiteDef& s = sites[i];
    const std::string where = "site " + std::to_string(i) + " '" + s.name + "': ";
    if (s.name.empty()) return fail("site " + std::to_string(i) + " has an empty name");
    if (!site_names.insert(s.name).second) return fail(where + "duplicate name");
    if (s.segment < 0 || static_cast<std::size_t>(s.segment) >= segments.size())
      return fail(where + "segment index " + std::to_string(s.segment) + " out of range");
    if (!is_finite(s.offset)) return fail(where + "offset is not finite");
  }
  Skeleton skeleton;
  skeleton.segments_ = std::move(segments);
  skeleton.sites_ = std::move(sites);
  return skeleton;
}

Vec3 Skeleton::rest_translation(std::size_t i) const {
  const SegmentDef& s = segments_[i];
  return s.link == LinkKind::kLine ? s.attach + s.length * s.rest_direction : s.attach;
}

std::optional<std::size_t> Skeleton::find_segment(std::string_view name) const {
  for (std::size_t i = 0; i < segments_.size(); ++i)
    if (segments_[i].name == name) return i;
  return std::nullopt;
}

std::optional<std::size_t> Skeleton::find_site(std::string_view name) const {
  for (std::size_t i = 0; i < sites_.size(); ++i)
    if (sites_[i].name == name) return i;
  return std::nullopt;
}

}  // namespace interpose::motion
