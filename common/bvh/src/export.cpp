#define GLM_ENABLE_EXPERIMENTAL
#include "interpose/bvh/export.h"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <glm/gtx/euler_angles.hpp>
#include <set>

#include "interpose/motion/kinematics.h"

namespace interpose::bvh {

glm::dvec3 euler_angles(const motion::Quat& q, EulerOrder order) {
  const glm::dmat4 m = glm::mat4_cast(glm::dquat(q.w, q.x, q.y, q.z));
  glm::dvec3 a(0.0);
  if (order == EulerOrder::kZXY)
    glm::extractEulerAngleZXY(m, a[0], a[1], a[2]);
  else
    glm::extractEulerAngleZYX(m, a[0], a[1], a[2]);
  return a;
}

namespace {

std::string sanitize(const std::string& name) {
  std::string s = name;
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f' || c == '{' || c == '}') c = '_';
  return s;
}

void put(std::string& out, float v) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  (void)ec;  // 32 chars always suffice for a float
  out.append(buffer, ptr);
}

void put_vec(std::string& out, const motion::Vec3& v) {
  put(out, v.x), out += ' ', put(out, v.y), out += ' ', put(out, v.z);
}

}  // namespace

bool write_bvh(std::ostream& out, const motion::Skeleton& skeleton, std::span<const motion::Pose> poses,
               double frame_time, const ExportOptions& options, std::string* error) {
  auto fail = [&](std::string why) {
    if (error) *error = "bvh export: " + std::move(why);
    return false;
  };
  if (!(frame_time > 0.0) || !std::isfinite(frame_time)) return fail("frame_time must be finite and > 0");
  if (!(options.units_per_metre > 0.0f) || !std::isfinite(options.units_per_metre))
    return fail("units_per_metre must be finite and > 0");
  const std::size_t n = skeleton.segment_count();
  for (std::size_t f = 0; f < poses.size(); ++f) {
    if (poses[f].segment_count() != n)
      return fail("pose " + std::to_string(f) + " has " + std::to_string(poses[f].segment_count()) +
                  " segments, the skeleton has " + std::to_string(n));
    std::size_t bad = 0;
    if (const char* why = motion::validate_pose(poses[f], &bad))
      return fail("pose " + std::to_string(f) + ", segment '" + skeleton.segment(bad).name + "': " + why);
  }
  std::set<std::string> names;
  for (const motion::SegmentDef& s : skeleton.segments())
    if (!names.insert(sanitize(s.name)).second)
      return fail("segment name '" + s.name + "' collides with another after replacing whitespace");

  // Local poses of every frame.
  std::vector<motion::LocalPose> locals(poses.size(), motion::LocalPose(n));
  for (std::size_t f = 0; f < poses.size(); ++f) motion::to_local(skeleton, poses[f], locals[f]);
  const float scale = options.units_per_metre;

  // Which non-root segments need position channels.
  std::vector<bool> moving(n, false);
  for (std::size_t i = 1; i < n; ++i)
    for (const motion::LocalPose& l : locals)
      if (glm::length(l.translations[i] - skeleton.rest_translation(i)) > options.translation_tolerance) {
        moving[i] = true;
        break;
      }

  // Depth-first order.
  std::vector<std::vector<std::size_t>> children(n);
  for (std::size_t i = 1; i < n; ++i) children[static_cast<std::size_t>(skeleton.segment(i).parent)].push_back(i);
  std::vector<std::vector<std::size_t>> sites(n);
  for (std::size_t s = 0; s < skeleton.sites().size(); ++s)
    sites[static_cast<std::size_t>(skeleton.sites()[s].segment)].push_back(s);

  const char* rotation_names =
      options.order == EulerOrder::kZXY ? "Zrotation Xrotation Yrotation" : "Zrotation Yrotation Xrotation";
  std::string text = "HIERARCHY\n";
  std::vector<std::size_t> order;
  struct Item {
    std::size_t segment;
    bool close;
  };
  std::vector<Item> stack{{0, false}};
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    const std::size_t i = item.segment;
    // Depth of i for indentation.
    std::size_t depth = 0;
    for (int p = skeleton.segment(i).parent; p >= 0; p = skeleton.segment(static_cast<std::size_t>(p)).parent) ++depth;
    const std::string indent(depth, '\t');
    if (item.close) {
      for (std::size_t s : sites[i]) {
        text += indent + "\tEnd Site\n" + indent + "\t{\n" + indent + "\t\tOFFSET ";
        put_vec(text, skeleton.sites()[s].offset * scale);
        text += "\n" + indent + "\t}\n";
      }
      text += indent + "}\n";
      continue;
    }
    order.push_back(i);
    text += indent + (i == 0 ? "ROOT " : "JOINT ") + sanitize(skeleton.segment(i).name) + "\n" + indent + "{\n";
    text += indent + "\tOFFSET ";
    if (i == 0)
      text += "0 0 0";
    else
      put_vec(text, (moving[i] && !locals.empty() ? locals[0].translations[i] : skeleton.rest_translation(i)) * scale);
    text += "\n" + indent + "\tCHANNELS ";
    text += (i == 0 || moving[i]) ? "6 Xposition Yposition Zposition " : "3 ";
    text += rotation_names;
    text += "\n";
    stack.push_back({i, true});
    for (auto c = children[i].rbegin(); c != children[i].rend(); ++c) stack.push_back({*c, false});
  }

  text += "MOTION\nFrames: " + std::to_string(poses.size()) + "\nFrame Time: ";
  {
    char buffer[40];
    const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, frame_time);
    (void)ec;
    text.append(buffer, ptr);
  }
  text += "\n";
  out << text;
  text.clear();
  for (const motion::LocalPose& l : locals) {
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t i = order[k];
      if (k > 0) text += ' ';
      if (i == 0 || moving[i]) put_vec(text, l.translations[i] * scale), text += ' ';
      const glm::dvec3 a = glm::degrees(euler_angles(l.rotations[i], options.order));
      put(text, static_cast<float>(a[0])), text += ' ';
      put(text, static_cast<float>(a[1])), text += ' ';
      put(text, static_cast<float>(a[2]));
    }
    text += '\n';
    out << text;
    text.clear();
  }
  if (!out) return fail("write failed");
  return true;
}

bool save_bvh(const std::filesystem::path& path, const motion::Skeleton& skeleton,
              std::span<const motion::Pose> poses, double frame_time, const ExportOptions& options,
              std::string* error) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    if (error) *error = "bvh export: cannot create " + path.string();
    return false;
  }
  if (!write_bvh(out, skeleton, poses, frame_time, options, error)) return false;
  out.close();
  if (!out) {
    if (error) *error = "bvh export: write failed for " + path.string();
    return false;
  }
  return true;
}

}  // namespace interpose::bvh
