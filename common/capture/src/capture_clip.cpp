#include "interpose/capture/capture_clip.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "interpose/bvh/discontinuity.h"
#include "interpose/bvh/raw.h"
#include "interpose/motions/gait_builder.h"

namespace interpose::capture {

namespace {

using motion::Vec3;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool has_point(const motion::Skeleton& skeleton, const std::string& name) {
  return skeleton.find_site(name) || skeleton.find_segment(name);
}

// A left (side 'l') or right ('r') marker in a joint name.
bool has_side_marker(const std::string& name, char side) {
  const std::string l = lower(name);
  const std::string word = side == 'l' ? "left" : "right";
  if (l.find(word) != std::string::npos) return true;
  const std::string a = std::string("_") + side, b = std::string(1, side) + "_";
  if (l.find(a + "_") != std::string::npos || l.ends_with(a) || l.starts_with(b) || l.find("_" + b) != std::string::npos)
    return true;
  // lFoot / rFoot (cgspeed Daz-friendly): a leading side letter before an upper-case letter.
  return name.size() >= 2 && name[0] == side && std::isupper(static_cast<unsigned char>(name[1]));
}

std::optional<std::string> find_foot(const motion::Skeleton& skeleton, char side) {
  static const char* const kLeft[] = {"LeftFoot", "lFoot", "CC_Base_L_Foot", "Foot_L", "LeftAnkle", "left_foot"};
  static const char* const kRight[] = {"RightFoot", "rFoot", "CC_Base_R_Foot", "Foot_R", "RightAnkle", "right_foot"};
  for (const char* name : side == 'l' ? kLeft : kRight)
    if (has_point(skeleton, name)) return std::string(name);
  for (const motion::SegmentDef& s : skeleton.segments()) {
    const std::string l = lower(s.name);
    if ((l.find("foot") != std::string::npos || l.find("ankle") != std::string::npos) && has_side_marker(s.name, side) &&
        !has_side_marker(s.name, side == 'l' ? 'r' : 'l'))
      return s.name;
  }
  return std::nullopt;
}

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double horizontal(const Vec3& d) { return std::hypot(static_cast<double>(d.x), static_cast<double>(d.z)); }

// Least-squares slope of y over x; 0 with fewer than 2 distinct x.
double fit_slope(const std::vector<std::pair<double, double>>& xy) {
  if (xy.size() < 2) return 0.0;
  double mx = 0, my = 0;
  for (auto [x, y] : xy) mx += x, my += y;
  mx /= static_cast<double>(xy.size()), my /= static_cast<double>(xy.size());
  double sxy = 0, sxx = 0;
  for (auto [x, y] : xy) sxy += (x - mx) * (y - my), sxx += (x - mx) * (x - mx);
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

constexpr double kDeg = 180.0 / std::numbers::pi;

}  // namespace

std::optional<FootNames> find_feet(const motion::Skeleton& skeleton, const FootNames& override_names,
                                   std::string* error) {
  FootNames out;
  for (auto [given, side, result] : {std::tuple{&override_names.left, 'l', &out.left},
                                     std::tuple{&override_names.right, 'r', &out.right}}) {
    if (!given->empty()) {
      if (!has_point(skeleton, *given)) {
        if (error) *error = "no site or segment named '" + *given + "' (given as the " + (side == 'l' ? "left" : "right") + " foot)";
        return std::nullopt;
      }
      *result = *given;
      continue;
    }
    const auto found = find_foot(skeleton, side);
    if (!found) {
      if (error)
        *error = std::string("cannot find the ") + (side == 'l' ? "left" : "right") +
                 " foot: no joint named LeftFoot/lFoot/CC_Base_L_Foot/Foot_L/LeftAnkle/left_foot (or the right-side "
                 "equivalents) and no joint whose name holds 'foot' or 'ankle' and a side marker; name it explicitly";
      return std::nullopt;
    }
    *result = *found;
  }
  return out;
}

std::optional<CaptureClip> reroot(const std::string& file, const motion::Skeleton& skeleton,
                                  const motions::Clip& clip, std::size_t root, std::string* error) {
  const std::size_t n = skeleton.segment_count();
  if (root >= n || clip.segment_count != n) {
    if (error) *error = file + ": cannot re-root at segment " + std::to_string(root) + " (skeleton has " +
                        std::to_string(n) + " segments, clip " + std::to_string(clip.segment_count) + ")";
    return std::nullopt;
  }
  std::vector<int> map(n, -1);
  std::vector<std::size_t> kept;
  for (std::size_t i = root; i < n; ++i) {
    const int parent = skeleton.segment(i).parent;
    if (i == root || (parent >= 0 && map[static_cast<std::size_t>(parent)] >= 0)) {
      map[i] = static_cast<int>(kept.size());
      kept.push_back(i);
    }
  }
  std::vector<motion::SegmentDef> segments;
  for (std::size_t i : kept) {
    motion::SegmentDef def = skeleton.segment(i);
    if (i == root) {
      def.parent = -1;
      def.attach = Vec3(0.0f);
    } else {
      def.parent = map[static_cast<std::size_t>(def.parent)];
    }
    segments.push_back(std::move(def));
  }
  std::vector<motion::SiteDef> sites;
  for (const motion::SiteDef& s : skeleton.sites())
    if (map[static_cast<std::size_t>(s.segment)] >= 0) sites.push_back({s.name, map[static_cast<std::size_t>(s.segment)], s.offset});
  std::string why;
  auto rerooted = motion::Skeleton::Create(std::move(segments), std::move(sites), &why);
  if (!rerooted) {
    if (error) *error = file + ": re-rooted skeleton invalid: " + why;
    return std::nullopt;
  }
  CaptureClip out{file, std::move(*rerooted), {}, {}, {}, 1.0};
  for (std::size_t i = 0; i < root; ++i) out.dropped_segments.push_back(skeleton.segment(i).name);
  for (std::size_t i = root; i < n; ++i)
    if (map[i] < 0) out.dropped_segments.push_back(skeleton.segment(i).name);
  out.clip.name = clip.name.empty() ? file : clip.name;
  out.clip.segment_count = kept.size();
  out.clip.frame_rate_hz = clip.frame_rate_hz;
  for (std::size_t f = 0; f < clip.frame_count(); ++f) {
    const motion::PoseConstView src = clip.frame(f);
    const motion::PoseView dst = out.clip.append_frame();
    for (std::size_t k = 0; k < kept.size(); ++k) {
      dst.set_position(k, src.position(kept[k]));
      dst.set_orientation(k, src.orientation(kept[k]));
    }
  }
  return out;
}

std::optional<CaptureClip> make_capture(const std::string& file, const motion::Skeleton& skeleton,
                                        const motions::Clip& clip, const FootNames& feet, std::string* error) {
  auto out = reroot(file, skeleton, clip, bvh::body_root(skeleton), error);
  if (!out) return std::nullopt;
  std::string why;
  const auto resolved = find_feet(out->skeleton, feet, &why);
  if (!resolved) {
    if (error) *error = file + ": " + why;
    return std::nullopt;
  }
  out->feet = *resolved;
  return out;
}

std::optional<CaptureClip> load_capture(const std::filesystem::path& path, const LoadOptions& options,
                                        std::string* error) {
  bvh::ParseError parse_error;
  const auto raw = bvh::load(path, &parse_error);
  if (!raw) {
    if (error) *error = parse_error.to_string();
    return std::nullopt;
  }
  std::string why;
  const auto converted = bvh::convert(*raw, options.convert, &why);
  if (!converted) {
    if (error) *error = path.filename().string() + ": " + why;
    return std::nullopt;
  }
  motions::Clip clip;
  clip.name = path.filename().string();
  clip.segment_count = converted->skeleton.segment_count();
  clip.frame_rate_hz = converted->fps();
  clip.poses.reserve(converted->poses.size() * clip.floats_per_pose());
  for (const motion::Pose& p : converted->poses) {
    const auto floats = p.view().floats();
    clip.poses.insert(clip.poses.end(), floats.begin(), floats.end());
  }
  auto out = make_capture(clip.name, converted->skeleton, clip, options.feet, error);
  if (out) out->source_units_to_metres = converted->units_to_metres;
  return out;
}

const char* issue_kind_name(IssueKind kind) {
  switch (kind) {
    case IssueKind::kRootJump: return "root_jump";
    case IssueKind::kSegmentJump: return "segment_jump";
    case IssueKind::kInvalidPose: return "invalid_pose";
    case IssueKind::kStanding: return "standing";
    case IssueKind::kTooShort: return "too_short";
    case IssueKind::kFewCycles: return "few_cycles";
  }
  return "?";
}

ClipAnalysis analyze_clip(const CaptureClip& capture, const AnalysisOptions& options) {
  ClipAnalysis a;
  a.file = capture.file;
  const motions::Clip& clip = capture.clip;
  const std::size_t n = clip.frame_count();
  a.source_frames = n;
  a.frame_rate_hz = clip.frame_rate_hz;
  auto reject = [&](IssueKind kind, std::size_t frame, std::string why) {
    a.rejected = true;
    a.reject_reason = capture.file + ": frame " + std::to_string(frame) + ": " + why;
    a.issues.push_back({kind, frame, false, a.reject_reason});
    return a;
  };
  if (!(clip.frame_rate_hz > 0.0) || !std::isfinite(clip.frame_rate_hz) || clip.segment_count == 0)
    return reject(IssueKind::kInvalidPose, 0, "no valid frame rate or segments");
  if (n < 4) return reject(IssueKind::kTooShort, 0, "only " + std::to_string(n) + " frames; too short for a walk");
  const double dt = 1.0 / clip.frame_rate_hz;

  // 1. Invalid poses: trimmed at the ends, rejected inside.
  std::size_t first = 0, last = n - 1;  // usable range, inclusive
  std::vector<std::size_t> invalid;
  for (std::size_t f = 0; f < n; ++f) {
    std::size_t seg = 0;
    if (motion::validate_pose(clip.frame(f), &seg)) invalid.push_back(f);
  }
  for (std::size_t f : invalid) {
    if (f < options.edge_frames) {
      first = std::max(first, f + 1);
    } else if (f + options.edge_frames >= n) {
      last = std::min(last, f - 1);
    } else {
      std::size_t seg = 0;
      const char* why = motion::validate_pose(clip.frame(f), &seg);
      return reject(IssueKind::kInvalidPose, f,
                    std::string("invalid pose (") + why + ", segment '" + capture.skeleton.segment(seg).name +
                        "') inside the take; not trimmed");
    }
  }
  if (first > 0)
    a.issues.push_back({IssueKind::kInvalidPose, 0, true,
                        capture.file + ": frames 0.." + std::to_string(first - 1) + " trimmed: invalid pose (non-finite or non-unit)"});
  if (last + 1 < n)
    a.issues.push_back({IssueKind::kInvalidPose, last + 1, true,
                        capture.file + ": frames " + std::to_string(last + 1) + ".." + std::to_string(n - 1) +
                            " trimmed: invalid pose (non-finite or non-unit)"});
  if (last < first + 3) return reject(IssueKind::kTooShort, first, "fewer than 4 valid frames");

  // 2. Body-root jumps on the valid range.
  {
    std::vector<motion::Pose> poses;
    for (std::size_t f = first; f <= last; ++f) {
      motion::Pose p(clip.segment_count);
      std::copy(clip.frame(f).data, clip.frame(f).data + clip.floats_per_pose(), p.view().data);
      poses.push_back(std::move(p));
    }
    const std::size_t base = first;
    std::size_t new_first = first, new_last = last;
    // The body root first, then every other segment (a limb that teleports
    // for a frame, as CMU 74_01's right hand at frame 0).
    for (std::size_t seg = 0; seg < clip.segment_count; ++seg) {
      const bvh::JumpOptions jump_options{seg, options.jump_max_speed_m_s, options.jump_median_factor};
      const IssueKind kind = seg == 0 ? IssueKind::kRootJump : IssueKind::kSegmentJump;
      for (const bvh::PositionJump& j : bvh::find_position_jumps(poses, dt, jump_options)) {
        const std::size_t f = base + j.frame;  // jump between f - 1 and f
        const std::string what = std::string(seg == 0 ? "body root '" : "segment '") +
                                 capture.skeleton.segment(seg).name + "' jumps " + fmt(j.distance, 2) +
                                 " m between frames " + std::to_string(f - 1) + " and " + std::to_string(f);
        if (f - base <= options.edge_frames) {
          if (f > new_first)
            a.issues.push_back({kind, new_first, true,
                                capture.file + ": frame " + std::to_string(f) + ": " + what + "; frames " +
                                    std::to_string(new_first) + ".." + std::to_string(f - 1) + " trimmed"});
          new_first = std::max(new_first, f);
        } else if (f + options.edge_frames > last) {
          if (f <= new_last)
            a.issues.push_back({kind, f, true,
                                capture.file + ": frame " + std::to_string(f) + ": " + what + "; frames " +
                                    std::to_string(f) + ".." + std::to_string(new_last) + " trimmed"});
          new_last = std::min(new_last, f - 1);
        } else {
          return reject(kind, f, what + " inside the take; not trimmed");
        }
      }
    }
    first = new_first, last = new_last;
    if (last < first + 3) return reject(IssueKind::kTooShort, first, "fewer than 4 frames left after trimming jumps");
  }

  // 3. Walking section: smoothed horizontal root speed above the threshold.
  const auto h = static_cast<std::size_t>(std::max(1.0, std::round(0.5 * options.speed_window_s * clip.frame_rate_hz)));
  std::vector<char> walking(n, 0);
  for (std::size_t f = first; f <= last; ++f) {
    const std::size_t lo = f >= first + h ? f - h : first;
    const std::size_t hi = std::min(last, f + h);
    const double speed = horizontal(clip.frame(hi).position(0) - clip.frame(lo).position(0)) / ((hi - lo) * dt);
    walking[f] = speed >= options.walk_speed_m_s;
  }
  // Bridge short slow gaps, then take the longest run.
  const auto bridge = static_cast<std::size_t>(options.bridge_s * clip.frame_rate_hz);
  for (std::size_t f = first; f <= last;) {
    if (walking[f]) { ++f; continue; }
    std::size_t g = f;
    while (g <= last && !walking[g]) ++g;
    if (f > first && g <= last && g - f < bridge) std::fill(walking.begin() + static_cast<std::ptrdiff_t>(f), walking.begin() + static_cast<std::ptrdiff_t>(g), 1);
    f = g;
  }
  std::size_t best_start = 0, best_len = 0;
  for (std::size_t f = first; f <= last;) {
    if (!walking[f]) { ++f; continue; }
    std::size_t g = f;
    while (g <= last && walking[g]) ++g;
    if (g - f > best_len) best_start = f, best_len = g - f;
    f = g;
  }
  if (best_len == 0)
    return reject(IssueKind::kTooShort, first,
                  "the body root never moves at " + fmt(options.walk_speed_m_s, 2) + " m/s or more; not a walk");
  const double walk_seconds = (best_len - 1) * dt;
  if (walk_seconds < options.min_walk_s)
    return reject(IssueKind::kTooShort, best_start,
                  "the walking section (frames " + std::to_string(best_start) + ".." +
                      std::to_string(best_start + best_len - 1) + ", " + fmt(walk_seconds, 2) + " s) is shorter than " +
                      fmt(options.min_walk_s, 2) + " s");
  if (best_start > first)
    a.issues.push_back({IssueKind::kStanding, first, true,
                        capture.file + ": frames " + std::to_string(first) + ".." + std::to_string(best_start - 1) +
                            " not used: body root slower than " + fmt(options.walk_speed_m_s, 2) + " m/s (standing)"});
  const std::size_t best_end = best_start + best_len - 1;
  if (best_end < last)
    a.issues.push_back({IssueKind::kStanding, best_end + 1, true,
                        capture.file + ": frames " + std::to_string(best_end + 1) + ".." + std::to_string(last) +
                            " not used: body root slower than " + fmt(options.walk_speed_m_s, 2) + " m/s (standing)"});
  a.first_frame = best_start;
  a.last_frame = best_end;
  a.section_rate_hz = options.section_rate_hz > 0.0 && options.section_rate_hz < clip.frame_rate_hz
                          ? options.section_rate_hz
                          : clip.frame_rate_hz;
  std::sort(a.issues.begin(), a.issues.end(), [](const ClipIssue& x, const ClipIssue& y) { return x.frame < y.frame; });

  // 4. Touchdowns and the measures over whole cycles.
  const motions::Clip section = walking_section(capture, a);
  std::string why;
  const auto left = motions::find_body_point(capture.skeleton, capture.feet.left, &why);
  const auto right = motions::find_body_point(capture.skeleton, capture.feet.right, &why);
  if (!left || !right) return reject(IssueKind::kInvalidPose, best_start, why);
  const Vec3 travel = section.frame(section.frame_count() - 1).position(0) - section.frame(0).position(0);
  const double threshold = options.contact_speed_fraction * horizontal(travel) / section.duration();
  const std::vector<double> lt = motions::touchdown_times(section, *left, threshold);
  const std::vector<double> rt = motions::touchdown_times(section, *right, threshold);
  a.left_touchdowns = lt.size();
  a.right_touchdowns = rt.size();
  motion::Pose p0(section.segment_count), p1(section.segment_count);
  struct Chord {
    double t0, t1;
    Vec3 d;
  };
  std::vector<Chord> chords;
  std::vector<double> intervals;
  for (const std::vector<double>* times : {&lt, &rt})
    for (std::size_t i = 0; i + 1 < times->size(); ++i) {
      const double t0 = (*times)[i], t1 = (*times)[i + 1];
      motions::sample_clip(section, t0, p0.view());
      motions::sample_clip(section, t1, p1.view());
      chords.push_back({t0, t1, p1.position(0) - p0.position(0)});
      intervals.push_back(t1 - t0);
    }
  a.cycles = lt.size() >= 2 ? lt.size() - 1 : 0;
  if (chords.empty())
    return reject(IssueKind::kFewCycles, best_start,
                  "no complete gait cycle in the walking section (" + std::to_string(lt.size()) + " left and " +
                      std::to_string(rt.size()) + " right touchdowns of '" + capture.feet.left + "' / '" +
                      capture.feet.right + "')");
  double path = 0.0, time = 0.0;
  std::vector<std::pair<double, double>> headings;  // (mid time, heading rad), unwrapped below
  std::sort(chords.begin(), chords.end(), [](const Chord& x, const Chord& y) { return x.t0 < y.t0; });
  for (const Chord& c : chords) {
    path += horizontal(c.d);
    time += c.t1 - c.t0;
    double heading = std::atan2(static_cast<double>(c.d.x), static_cast<double>(c.d.z));
    if (!headings.empty()) {
      while (heading - headings.back().second > std::numbers::pi) heading -= 2.0 * std::numbers::pi;
      while (heading - headings.back().second < -std::numbers::pi) heading += 2.0 * std::numbers::pi;
    }
    headings.push_back({0.5 * (c.t0 + c.t1), heading});
  }
  a.speed_m_s = path / time;
  a.step_length_m = 0.5 * path / static_cast<double>(chords.size());
  a.cycle_duration_s = median(intervals);
  a.turn_rate_deg_s = headings.size() >= 2 ? fit_slope(headings) * kDeg : 0.0;
  if (chords.size() < 3)
    a.issues.push_back({IssueKind::kFewCycles, best_start, false,
                        capture.file + ": only " + std::to_string(chords.size()) +
                            " cycle(s) in the walking section; turn rate and slope are rough"});

  // Slope: footprint heights over the distance the root has walked.
  std::vector<double> arc(section.frame_count(), 0.0);
  for (std::size_t f = 1; f < section.frame_count(); ++f)
    arc[f] = arc[f - 1] + horizontal(section.frame(f).position(0) - section.frame(f - 1).position(0));
  auto arc_at = [&](double t) {
    const double x = std::clamp(t * section.frame_rate_hz, 0.0, static_cast<double>(section.frame_count() - 1));
    const auto i = static_cast<std::size_t>(x);
    if (i + 1 >= section.frame_count()) return arc.back();
    return arc[i] + (x - static_cast<double>(i)) * (arc[i + 1] - arc[i]);
  };
  std::vector<std::pair<double, double>> prints;
  for (auto [times, foot] : {std::pair{&lt, *left}, std::pair{&rt, *right}})
    for (double t : *times) {
      // The footprint: where the foot is slowest within 0.3 s after touchdown
      // (planted; the contact threshold fires while it still settles).
      const auto f0 = static_cast<std::size_t>(std::ceil(t * section.frame_rate_hz));
      const std::size_t f1 = std::min(section.frame_count() - 1,
                                      f0 + static_cast<std::size_t>(0.3 * section.frame_rate_hz));
      std::size_t best = f0;
      double slowest = -1.0;
      for (std::size_t f = std::max<std::size_t>(f0, 1); f <= f1; ++f) {
        const double v = glm::length(motion::transform_point(section.frame(f), foot.segment, foot.offset) -
                                     motion::transform_point(section.frame(f - 1), foot.segment, foot.offset));
        if (slowest < 0.0 || v < slowest) slowest = v, best = f;
      }
      if (best >= section.frame_count()) continue;
      const double tb = static_cast<double>(best) / section.frame_rate_hz;
      prints.push_back({arc_at(tb), motion::transform_point(section.frame(best), foot.segment, foot.offset).y});
    }
  a.slope_deg = prints.size() >= 3 ? std::atan(fit_slope(prints)) * kDeg : 0.0;
  const double rise = section.frame(section.frame_count() - 1).position(0).y - section.frame(0).position(0).y;
  a.root_slope_deg = arc.back() > 0.0 ? std::atan(rise / arc.back()) * kDeg : 0.0;
  return a;
}

motions::Clip walking_section(const CaptureClip& capture, const ClipAnalysis& analysis) {
  motions::Clip out;
  out.name = capture.clip.name;
  out.segment_count = capture.clip.segment_count;
  out.frame_rate_hz = capture.clip.frame_rate_hz;
  const std::size_t floats = capture.clip.floats_per_pose();
  out.poses.assign(capture.clip.poses.begin() + static_cast<std::ptrdiff_t>(analysis.first_frame * floats),
                   capture.clip.poses.begin() + static_cast<std::ptrdiff_t>((analysis.last_frame + 1) * floats));
  if (!(analysis.section_rate_hz > 0.0) || analysis.section_rate_hz >= out.frame_rate_hz) return out;
  const double span = out.duration();
  const auto count = static_cast<std::uint32_t>(std::floor(span * analysis.section_rate_hz + 1e-9)) + 1;
  if (count < 2) return out;
  motions::Clip resampled;
  resampled.name = out.name;
  resampled.segment_count = out.segment_count;
  resampled.frame_rate_hz = (count - 1) / span;
  motions::resample_span(out, 0.0, span, count, true, resampled.poses);
  return resampled;
}

}  // namespace interpose::capture
