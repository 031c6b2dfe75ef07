#include "interpose/motions/synthetic_walker.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "interpose/motion/tracker_figure.h"

namespace interpose::motions {

namespace {

using motion::Quat;
using motion::Vec3;
namespace tr = motion::tracker;

constexpr double kPi = 3.14159265358979323846;
constexpr double kStanceFraction = 0.6;
constexpr double kAnkleHeight = tr::kHipsHeight - tr::kThighLength - tr::kShinLength;  // rest pose, 0.05 m
constexpr double kMaxLegExtension = 0.97;
constexpr double kBob = 0.012;
constexpr double kLift = 0.07;

Quat axis_angle(double angle, const Vec3& axis) { return glm::angleAxis(static_cast<float>(angle), axis); }
const Vec3 kX(1.0f, 0.0f, 0.0f), kY(0.0f, 1.0f, 0.0f), kZ(0.0f, 0.0f, 1.0f);

double seeded_unit(std::mt19937& rng) { return static_cast<double>(rng() >> 8) / 16777216.0; }

struct Perturbation {
  double amplitude[3], frequency[3], phase[3];
  double at(double t) const {
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) sum += amplitude[i] * std::sin(2.0 * kPi * frequency[i] * t + phase[i]);
    return sum;
  }
};

Perturbation random_perturbation(std::mt19937& rng, double amplitude) {
  Perturbation p{};
  for (int i = 0; i < 3; ++i) {
    p.amplitude[i] = amplitude / 3.0;
    p.frequency[i] = 0.2 + 0.5 * seeded_unit(rng);
    p.phase[i] = 2.0 * kPi * seeded_unit(rng);
  }
  return p;
}

// Ankle position of a foot that lands at phase `touchdown` (mod 1).
Vec3 ankle_target(double cycle_position, double touchdown, double stride, double slope_tan, double lateral) {
  // Cycle count since this foot's first landing, and the phase within its cycle.
  const double local = cycle_position - touchdown;
  const double cycle = std::floor(local);
  const double phase = local - cycle;
  // Footprint of the landing that began this cycle: 0.6 L (= 0.3 stride) ahead
  // of the hips at that instant; the hips travel `stride` per cycle.
  const double landing_z = stride * (cycle + touchdown) + 0.5 * kStanceFraction * stride;
  double z = landing_z;
  double lift = 0.0;
  if (phase > kStanceFraction) {
    const double swing = (phase - kStanceFraction) / (1.0 - kStanceFraction);
    z = landing_z + stride * 0.5 * (1.0 - std::cos(kPi * swing));
    lift = kLift * std::sin(kPi * swing);
  }
  return Vec3(static_cast<float>(lateral), static_cast<float>(z * slope_tan + kAnkleHeight + lift), static_cast<float>(z));
}

// Two-link leg: lower-leg origin (knee) and orientation for an ankle target.
void solve_leg(const Vec3& hip, const Vec3& ankle, const Vec3& lateral_axis, Vec3* knee, Quat* orientation) {
  const float thigh = tr::kThighLength, shin = tr::kShinLength;
  Vec3 to_ankle = ankle - hip;
  float r = glm::length(to_ankle);
  const Vec3 e = to_ankle / r;
  r = std::min(r, 0.9999f * (thigh + shin));
  const float along = (r * r + thigh * thigh - shin * shin) / (2.0f * r);
  const float across = std::sqrt(std::max(0.0f, thigh * thigh - along * along));
  const Vec3 forward = glm::normalize(glm::cross(e, lateral_axis));
  *knee = hip + along * e + across * forward;
  const Vec3 y = glm::normalize(*knee - (hip + r * e));
  const Vec3 z = glm::normalize(glm::cross(lateral_axis, y));
  const Vec3 x = glm::cross(y, z);
  *orientation = motion::normalize_or_identity(glm::quat_cast(glm::mat3(x, y, z)));
}

}  // namespace

WalkerGait walker_gait(double slope_deg) {
  WalkerGait g;
  g.cycle_seconds = 1.10 + 0.006 * slope_deg;
  g.step_length_m = 0.66 - 0.004 * slope_deg;
  const double reach = kMaxLegExtension * (tr::kThighLength + tr::kShinLength);
  const double half = 0.5 * kStanceFraction * 2.0 * g.step_length_m;  // foot ahead/behind the hips at the extremes
  const double rise = half * std::fabs(std::tan(slope_deg * kPi / 180.0));
  g.hips_height_m = kAnkleHeight + std::sqrt(reach * reach - half * half) - rise;
  return g;
}

Clip synthesize_walk(const WalkerOptions& options) {
  if (!(options.slope_deg >= -20.0 && options.slope_deg <= 20.0))
    throw std::invalid_argument("synthetic walker: slope " + std::to_string(options.slope_deg) + " outside [-20, 20] degrees");
  if (!(options.frame_rate_hz > 0.0) || !std::isfinite(options.frame_rate_hz))
    throw std::invalid_argument("synthetic walker: frame rate must be finite and > 0");
  const WalkerGait gait = walker_gait(options.slope_deg);
  if (!(options.seconds >= 2.5 * gait.cycle_seconds) || !std::isfinite(options.seconds))
    throw std::invalid_argument("synthetic walker: a take needs at least 2.5 cycles (" +
                                std::to_string(2.5 * gait.cycle_seconds) + " s)");
  std::mt19937 rng(options.seed);
  const double start_phase = seeded_unit(rng);
  const Perturbation arm_noise = random_perturbation(rng, 0.03);
  const Perturbation lean_noise = random_perturbation(rng, 0.03);
  const Perturbation twist_noise = random_perturbation(rng, 0.03);

  const double slope = options.slope_deg * kPi / 180.0;
  const double slope_tan = std::tan(slope);
  const double stride = 2.0 * gait.step_length_m;
  Clip clip;
  clip.name = "synthetic_walk_" + std::to_string(options.slope_deg) + "deg";
  clip.segment_count = tr::kSegmentCount;
  clip.frame_rate_hz = options.frame_rate_hz;
  const auto frames = static_cast<std::size_t>(std::floor(options.seconds * options.frame_rate_hz)) + 1;
  for (std::size_t f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / options.frame_rate_hz;
    const double position = t / gait.cycle_seconds + start_phase;  // cycles since phase 0
    const double phase = position - std::floor(position);
    const double two_pi_phase = 2.0 * kPi * phase;
    const motion::PoseView pose = clip.append_frame();

    // Hips.
    const double hips_z = stride * position;
    const double hips_y = hips_z * slope_tan + gait.hips_height_m + kBob * (1.0 - std::cos(2.0 * two_pi_phase));
    const double hips_x = 0.02 * std::sin(two_pi_phase + 0.3);
    const double yaw = 0.07 * std::sin(two_pi_phase);
    const Quat hips_rotation = axis_angle(yaw, kY) * axis_angle(0.03 * std::sin(two_pi_phase + 1.0), kZ);
    const Vec3 hips(static_cast<float>(hips_x), static_cast<float>(hips_y), static_cast<float>(hips_z));
    pose.set_position(tr::kHips, hips);
    pose.set_orientation(tr::kHips, motion::normalize_or_identity(hips_rotation));

    // Legs.
    const Vec3 lateral = hips_rotation * kX;
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const float sign = left ? 1.0f : -1.0f;
      const Vec3 hip = hips + hips_rotation * Vec3(sign * tr::kHipHalfWidth, 0.0f, 0.0f);
      const Vec3 ankle = ankle_target(position, left ? 0.0 : 0.5, stride, slope_tan, sign * (tr::kHipHalfWidth + 0.01));
      Vec3 knee;
      Quat shin;
      solve_leg(hip, ankle, lateral, &knee, &shin);
      const std::size_t segment = left ? tr::kLeftLowerLeg : tr::kRightLowerLeg;
      pose.set_position(segment, knee);
      pose.set_orientation(segment, shin);
    }

    // Torso.
    const double lean = 0.06 + 0.5 * slope + 0.01 * std::sin(2.0 * two_pi_phase) + lean_noise.at(t);
    const Quat chest_rotation = motion::normalize_or_identity(axis_angle(-0.8 * yaw + twist_noise.at(t), kY) *
                                                              axis_angle(lean, kX));
    const Vec3 chest = hips + tr::kTorsoLength * (chest_rotation * kY);
    pose.set_position(tr::kChest, chest);
    pose.set_orientation(tr::kChest, chest_rotation);

    // Arms, counter-phase to the legs: the left arm is back when the left foot lands.
    const double swing_amplitude = 0.35 * (1.0 + 0.25 * t / options.seconds);
    for (int side = 0; side < 2; ++side) {
      const bool left = side == 0;
      const float sign = left ? 1.0f : -1.0f;
      const double swing = (left ? -1.0 : 1.0) * swing_amplitude * std::cos(two_pi_phase) + arm_noise.at(t);
      const double flex = 0.4 + 0.1 * swing / swing_amplitude;
      const Quat abduct = axis_angle(sign * 0.08, kZ);
      const Vec3 shoulder = chest + chest_rotation * Vec3(sign * tr::kShoulderHalfWidth, tr::kShoulderHeight, 0.0f);
      const Vec3 upper = chest_rotation * (abduct * (axis_angle(-swing, kX) * Vec3(0.0f, -1.0f, 0.0f)));
      const std::size_t segment = left ? tr::kLeftLowerArm : tr::kRightLowerArm;
      pose.set_position(segment, shoulder + tr::kUpperArmLength * upper);
      pose.set_orientation(segment, motion::normalize_or_identity(chest_rotation * abduct * axis_angle(-(swing + flex), kX)));
    }
  }
  return clip;
}

std::optional<motion::Database> synthetic_gait_database(GaitGridReport* report, std::string* error) {
  std::vector<Clip> clips;
  std::vector<GaitExample> examples;
  for (std::size_t i = 0; i < std::size(kWalkerSlopesDeg); ++i)
    clips.push_back(synthesize_walk({kWalkerSlopesDeg[i], 4.0, 60.0, static_cast<std::uint32_t>(i + 1)}));
  for (std::size_t i = 0; i < clips.size(); ++i) examples.push_back({&clips[i], static_cast<float>(kWalkerSlopesDeg[i])});
  GaitGridOptions options;
  options.grid_name = kWalkGridName;
  options.parameter_name = "slope_deg";
  auto grid = build_gait_grid(motion::tracker_figure(), examples, options, report, error);
  if (!grid) return std::nullopt;
  std::vector<motion::MotionGrid> grids;
  grids.push_back(std::move(*grid));
  return motion::Database::Create(motion::tracker_figure(), std::move(grids), error);
}

}  // namespace interpose::motions
