#include "interpose/bvh/convert.h"

#include <algorithm>
#include <cmath>

#include "interpose/motion/kinematics.h"

namespace interpose::bvh {

std::string_view translation_rule_name(TranslationRule rule) {
  switch (rule) {
    case TranslationRule::kAuto: return "auto";
    case TranslationRule::kOffsetPlusChannels: return "offset+channels";
    case TranslationRule::kChannelsReplaceOffset: return "channels";
  }
  return "?";
}

std::string_view length_unit_name(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return "m";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMillimetre: return "mm";
    case LengthUnit::kInch: return "in";
    case LengthUnit::kCmuUnit: return "cmu";
    case LengthUnit::kCustom: return "custom";
  }
  return "?";
}

float length_unit_metres(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 1.0f;
    case LengthUnit::kCentimetre: return 0.01f;
    case LengthUnit::kMillimetre: return 0.001f;
    case LengthUnit::kInch: return 0.0254f;
    case LengthUnit::kCmuUnit: return static_cast<float>(0.0254 / 0.45);
    case LengthUnit::kCustom: return 0.0f;
  }
  return 0.0f;
}

namespace {

constexpr LengthUnit kCandidates[] = {LengthUnit::kMetre, LengthUnit::kCentimetre, LengthUnit::kMillimetre,
                                      LengthUnit::kInch, LengthUnit::kCmuUnit};
constexpr double kFigureSizeMetres = 1.7;

glm::dvec3 axis_vector(int axis) {
  glm::dvec3 v(0.0);
  v[axis] = 1.0;
  return v;
}

}  // namespace

LengthUnit guess_length_unit(float figure_size_units) {
  LengthUnit best = LengthUnit::kMetre;
  double best_error = INFINITY;
  for (LengthUnit u : kCandidates) {
    const double error = std::fabs(std::log(figure_size_units * length_unit_metres(u) / kFigureSizeMetres));
    if (error < best_error) best_error = error, best = u;
  }
  return best;
}

std::vector<motion::Vec3> rest_positions(const RawClip& raw) {
  std::vector<motion::Vec3> out(raw.joints.size() + raw.end_sites.size());
  for (std::size_t i = 0; i < raw.joints.size(); ++i) {
    const RawJoint& j = raw.joints[i];
    out[i] = j.parent < 0 ? j.offset : out[static_cast<std::size_t>(j.parent)] + j.offset;
  }
  for (std::size_t s = 0; s < raw.end_sites.size(); ++s)
    out[raw.joints.size() + s] = out[static_cast<std::size_t>(raw.end_sites[s].joint)] + raw.end_sites[s].offset;
  return out;
}

motion::Quat local_rotation(const RawClip& raw, std::size_t f, std::size_t joint) {
  const RawJoint& j = raw.joints[joint];
  glm::dquat q(1.0, 0.0, 0.0, 0.0);
  for (std::size_t k = 0; k < j.channels.size(); ++k) {
    if (is_position(j.channels[k])) continue;
    const double degrees = raw.value(f, joint, k);
    q = q * glm::angleAxis(glm::radians(degrees), axis_vector(channel_axis(j.channels[k])));
  }
  return motion::Quat(glm::normalize(q));
}

namespace {

bool has_position_channels(const RawJoint& j) {
  return std::any_of(j.channels.begin(), j.channels.end(), [](Channel c) { return is_position(c); });
}

// Frame-f value of each position axis, NaN where the joint has no channel.
glm::vec3 position_values(const RawClip& raw, std::size_t f, std::size_t joint) {
  glm::vec3 v(NAN);
  const RawJoint& j = raw.joints[joint];
  for (std::size_t k = 0; k < j.channels.size(); ++k)
    if (is_position(j.channels[k])) v[channel_axis(j.channels[k])] = raw.value(f, joint, k);
  return v;
}

motion::Vec3 local_translation(const RawClip& raw, std::size_t f, std::size_t joint, TranslationRule rule) {
  const RawJoint& j = raw.joints[joint];
  motion::Vec3 t = j.offset;
  for (std::size_t k = 0; k < j.channels.size(); ++k) {
    if (!is_position(j.channels[k])) continue;
    const int axis = channel_axis(j.channels[k]);
    const float value = raw.value(f, joint, k);
    t[axis] = rule == TranslationRule::kChannelsReplaceOffset ? value : t[axis] + value;
  }
  return t;
}

// Largest axis-aligned extent (file units) of the body at frame 0 (at rest
// when the clip has no frames). The body is the subtree of the first joint,
// going down from the root, with more than one child joint: a chain of
// single-child joints above it (Bandai's joint_Root, iClone's RL_BoneRoot) may
// hold a world translation rather than a bone, which is not the figure's size.
float figure_extent(const RawClip& raw, TranslationRule rule) {
  const std::size_t n = raw.joints.size();
  std::vector<motion::Vec3> points(n);
  std::vector<motion::Quat> rotation(n, motion::Quat(1, 0, 0, 0));
  std::vector<motion::Vec3> site_points;
  if (raw.frame_count == 0) {
    points = rest_positions(raw);
    site_points.assign(points.begin() + static_cast<long>(n), points.end());
    points.resize(n);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const motion::Quat local = local_rotation(raw, 0, i);
      const motion::Vec3 t = local_translation(raw, 0, i, rule);
      const int p = raw.joints[i].parent;
      rotation[i] = p < 0 ? local : rotation[static_cast<std::size_t>(p)] * local;
      points[i] = p < 0 ? t : points[static_cast<std::size_t>(p)] + rotation[static_cast<std::size_t>(p)] * t;
    }
    for (const RawEndSite& e : raw.end_sites) {
      const auto j = static_cast<std::size_t>(e.joint);
      site_points.push_back(points[j] + rotation[j] * e.offset);
    }
  }
  std::vector<std::size_t> child_count(n, 0);
  for (std::size_t i = 1; i < n; ++i) ++child_count[static_cast<std::size_t>(raw.joints[i].parent)];
  std::size_t body = 0;
  while (child_count[body] == 1) {
    std::size_t child = body + 1;
    while (raw.joints[child].parent != static_cast<int>(body)) ++child;
    body = child;
  }
  if (child_count[body] == 0) body = 0;  // an unbranched chain: all of it
  std::vector<bool> in_body(n, false);
  motion::Vec3 lo(INFINITY), hi(-INFINITY);
  for (std::size_t i = body; i < n; ++i) {
    in_body[i] = i == body || (raw.joints[i].parent >= 0 && in_body[static_cast<std::size_t>(raw.joints[i].parent)]);
    if (in_body[i]) lo = glm::min(lo, points[i]), hi = glm::max(hi, points[i]);
  }
  for (std::size_t s = 0; s < raw.end_sites.size(); ++s)
    if (in_body[static_cast<std::size_t>(raw.end_sites[s].joint)])
      lo = glm::min(lo, site_points[s]), hi = glm::max(hi, site_points[s]);
  const motion::Vec3 size = hi - lo;
  return std::max({size.x, size.y, size.z});
}

}  // namespace

std::size_t body_root(const motion::Skeleton& skeleton) {
  const std::size_t n = skeleton.segment_count();
  std::vector<std::size_t> children(n, 0);
  for (std::size_t i = 1; i < n; ++i) ++children[static_cast<std::size_t>(skeleton.segment(i).parent)];
  std::size_t body = 0;
  while (children[body] == 1) {
    std::size_t child = body + 1;
    while (skeleton.segment(child).parent != static_cast<int>(body)) ++child;
    body = child;
  }
  return children[body] == 0 ? 0 : body;
}

std::optional<Clip> convert(const RawClip& raw, const ConvertOptions& options, std::string* error) {
  auto fail = [&](std::string why) -> std::optional<Clip> {
    if (error) *error = raw.source + ": " + std::move(why);
    return std::nullopt;
  };
  if (!(options.units_to_metres >= 0.0f) || !std::isfinite(options.units_to_metres))
    return fail("units_to_metres must be finite and >= 0 (0 = guess)");
  if (!(options.match_tolerance >= 0.0f) || !std::isfinite(options.match_tolerance))
    return fail("match_tolerance must be finite and >= 0");
  if (raw.joints.empty()) return fail("clip has no joints");

  // Translation rule.
  TranslationRule rule = options.translation;
  std::size_t tested = 0, matching = 0;
  if (raw.frame_count > 0) {
    for (std::size_t i = 1; i < raw.joints.size(); ++i) {
      const RawJoint& j = raw.joints[i];
      if (!has_position_channels(j) || glm::length(j.offset) <= 1e-6f) continue;
      ++tested;
      const glm::vec3 v = position_values(raw, 0, i);
      const float tolerance = std::max(1e-4f, options.match_tolerance * glm::length(j.offset));
      bool match = true;
      for (int a = 0; a < 3; ++a)
        if (!std::isnan(v[a]) && std::fabs(v[a] - j.offset[a]) > tolerance) match = false;
      if (match) ++matching;
    }
  }
  if (rule == TranslationRule::kAuto)
    rule = (matching > 0 && 2 * matching >= tested) ? TranslationRule::kChannelsReplaceOffset
                                                 : TranslationRule::kOffsetPlusChannels;

  // Units, from the figure's size at frame 0 (or at rest when there are no frames).
  const float extent = figure_extent(raw, rule);
  LengthUnit unit = LengthUnit::kCustom;
  float scale = options.units_to_metres;
  bool guessed = false;
  if (scale == 0.0f) {
    if (!(extent > 0.0f)) return fail("cannot guess units: the figure has zero size; give units_to_metres");
    unit = guess_length_unit(extent);
    scale = length_unit_metres(unit);
    guessed = true;
  } else {
    for (LengthUnit u : kCandidates)
      if (std::fabs(length_unit_metres(u) - scale) <= 1e-6f * length_unit_metres(u)) unit = u;
  }

  // Skeleton.
  std::vector<motion::SegmentDef> segments(raw.joints.size());
  for (std::size_t i = 0; i < raw.joints.size(); ++i) {
    segments[i].name = raw.joints[i].name;
    segments[i].parent = raw.joints[i].parent;
    segments[i].link = motion::LinkKind::kRigid;
    segments[i].attach = raw.joints[i].offset * scale;
  }
  std::vector<motion::SiteDef> sites;
  std::vector<int> sites_per_joint(raw.joints.size(), 0);
  for (const RawEndSite& e : raw.end_sites) {
    const int n = ++sites_per_joint[static_cast<std::size_t>(e.joint)];
    std::string name = raw.joints[static_cast<std::size_t>(e.joint)].name + "_end";
    if (n > 1) name += std::to_string(n);
    sites.push_back(motion::SiteDef{std::move(name), e.joint, e.offset * scale});
  }
  std::string skeleton_error;
  std::optional<motion::Skeleton> skeleton = motion::Skeleton::Create(std::move(segments), std::move(sites), &skeleton_error);
  if (!skeleton) return fail(skeleton_error);

  Clip clip{std::move(*skeleton), {}, raw.frame_time, unit, scale, guessed, extent, rule, matching, tested};

  // Poses.
  clip.poses.reserve(raw.frame_count);
  motion::LocalPose local(raw.joints.size());
  for (std::size_t f = 0; f < raw.frame_count; ++f) {
    for (std::size_t i = 0; i < raw.joints.size(); ++i) {
      local.rotations[i] = local_rotation(raw, f, i);
      local.translations[i] = local_translation(raw, f, i, rule) * scale;
    }
    motion::Pose pose(raw.joints.size());
    motion::to_absolute(clip.skeleton, local, pose.view());
    clip.poses.push_back(std::move(pose));
  }
  return clip;
}

}  // namespace interpose::bvh
