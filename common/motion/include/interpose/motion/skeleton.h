#pragma once
// An articulated figure: segments in a parent hierarchy with the fixed
// geometry needed to enforce limb lengths.
//
// Each segment has an origin (its centre of rotation) and an orientation. A
// segment's origin relative to its parent, expressed in the parent's frame, is
// its *local translation*. Two kinds of link fix that translation:
//  - Rigid: local translation == attach (BVH OFFSET; a segment bolted on).
//  - Line:  local translation == attach + length * d for a free unit direction
//           d. This is the paper's dashed line (Fig. 1): upper arm, thigh and
//           torso are lines from a shoulder/hip point on the parent to the
//           child's origin, so only their length is fixed, not their direction.
// Sites are named points fixed in a segment's frame (the hand at the end of the
// lower arm); reach grids are parameterized by a site's world position.
//
// Invariants (checked by Skeleton::Create): parents precede children (segment 0
// is the only root), names are unique and non-empty, numbers are finite, line
// lengths are > 0 and line rest directions are unit.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "interpose/motion/math.h"

namespace interpose::motion {

enum class LinkKind : std::uint8_t { kRigid = 0, kLine = 1 };

struct SegmentDef {
  std::string name;
  int parent = -1;        // index of the parent segment; -1 only for segment 0
  LinkKind link = LinkKind::kRigid;
  Vec3 attach{0.0f};      // parent frame, metres
  float length = 0.0f;    // line links only, metres
  Vec3 rest_direction{0.0f, -1.0f, 0.0f};  // line links only: direction in the rest pose (parent frame)
};

struct SiteDef {
  std::string name;
  int segment = 0;
  Vec3 offset{0.0f};  // segment frame, metres
};

class Skeleton {
 public:
  // Validates the definition; on failure returns nullopt and sets *error to a
  // message naming the offending segment or site.
  static std::optional<Skeleton> Create(std::vector<SegmentDef> segments, std::vector<SiteDef> sites,
                                        std::string* error);

  std::size_t segment_count() const { return segments_.size(); }
  const SegmentDef& segment(std::size_t i) const { return segments_[i]; }
  std::span<const SegmentDef> segments() const { return segments_; }
  std::span<const SiteDef> sites() const { return sites_; }

  // Rest local translation: attach for rigid links, attach + length * rest_direction for lines.
  Vec3 rest_translation(std::size_t i) const;

  std::optional<std::size_t> find_segment(std::string_view name) const;
  std::optional<std::size_t> find_site(std::string_view name) const;

  bool operator==(const Skeleton&) const = default;

 private:
  Skeleton() = default;
  std::vector<SegmentDef> segments_;
  std::vector<SiteDef> sites_;
};

bool operator==(const SegmentDef& a, const SegmentDef& b);
bool operator==(const SiteDef& a, const SiteDef& b);

}  // namespace interpose::motion
