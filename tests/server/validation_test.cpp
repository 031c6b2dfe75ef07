// Server-side validation of parameter updates (validation.h), one case per
// rule, on the embedded default database.
#include <gtest/gtest.h>

#include "default_database.h"
#include "interpose/server/validation.h"
#include "interpose/wire/quantize.h"
#include "interpose/writing/layout.h"

namespace interpose::testing {
namespace {

const motion::Database& db() { return default_database(); }

server::ValidationResult validate(pb::ParameterUpdate* update, std::uint32_t avatar = 7) {
  return server::validate_update(db(), server::ServerConfig{}, avatar, 100'000, update);
}

bool has_warning(const server::ValidationResult& r, pb::WarningCode code, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.code == code && w.message.find(text) != std::string::npos) return true;
  return false;
}

TEST(Validation, AnchorCoordinatesAndHeadingAreClampedWithAWarning) {
  pb::ParameterUpdate u;
  u.mutable_idle();
  u.mutable_anchor()->set_x_mm(5'000'000);
  u.mutable_anchor()->set_z_mm(-5'000'000);
  u.mutable_anchor()->set_heading_cdeg(40000);
  const auto r = validate(&u);
  ASSERT_TRUE(r.ok()) << r.error;
  const server::ServerConfig config;
  EXPECT_EQ(u.anchor().x_mm(), config.max_coordinate_mm);
  EXPECT_EQ(u.anchor().z_mm(), -config.max_coordinate_mm);
  EXPECT_EQ(u.anchor().heading_cdeg(), 18000);
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "anchor x"));
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "anchor heading"));
}

TEST(Validation, AnchorPhaseBeyondOneCycleIsAnError) {
  pb::ParameterUpdate u;
  u.mutable_walk()->set_slope_cdeg(100);
  u.mutable_anchor()->set_phase_q16(65536);
  const auto r = validate(&u);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error.find("phase_q16 = 65536"), std::string::npos) << r.error;
  u.mutable_anchor()->set_phase_q16(65535);
  EXPECT_TRUE(validate(&u).ok());
}

TEST(Validation, HelixTurnsCentreAndAxisAreClamped) {
  pb::ParameterUpdate u;
  pb::Helix* h = u.mutable_helix();
  h->set_radius_mm(100);
  h->set_turns_cturn(0);
  h->set_centre_y_mm(-9'000'000);
  h->set_axis_heading_cdeg(-20000);
  auto r = validate(&u);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(h->turns_cturn(), 1u);
  EXPECT_EQ(h->axis_heading_cdeg(), -18000);
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "helix turns"));
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "helix centre y"));
  h->set_turns_cturn(server::kMaxHelixTurnsCturn + 1);
  r = validate(&u);
  EXPECT_EQ(h->turns_cturn(), server::kMaxHelixTurnsCturn);
}

// The box face of one axis in wire units (mm): the bound b of a face is in
// the grid (its dequantized float, q / 1000 as in wire/quantize.h, lies in
// [origin, last]) and the next value outward is not.
bool in_axis(std::int32_t mm, const motion::GridAxis& axis) {
  const float m = wire::metres_from_mm(mm);
  return m >= axis.origin && m <= axis.last();
}

// Sets coordinate `axis` (0 x, 1 y, 2 z) of a reach target.
template <typename Target>
void set_coordinate(Target* t, int axis, std::int32_t mm) {
  if (axis == 0) t->set_x_mm(mm);
  if (axis == 1) t->set_y_mm(mm);
  if (axis == 2) t->set_z_mm(mm);
}
template <typename Target>
std::int32_t coordinate(const Target& t, int axis) {
  return axis == 0 ? t.x_mm() : axis == 1 ? t.y_mm() : t.z_mm();
}

// An update of the kind with the target's other coordinates inside both boxes.
pb::ParameterUpdate reach_motion_at(int axis, std::int32_t mm) {
  pb::ParameterUpdate u;
  pb::ReachMotion* r = u.mutable_reach_motion();
  r->set_x_mm(-200);
  r->set_y_mm(1200);
  r->set_z_mm(350);
  set_coordinate(r, axis, mm);
  return u;
}
pb::ParameterUpdate reach_pose_at(int axis, std::int32_t mm) {
  pb::ParameterUpdate u;
  pb::ReachPose* r = u.mutable_reach_pose();
  r->set_x_mm(-200);
  r->set_y_mm(1200);
  r->set_z_mm(350);
  set_coordinate(r, axis, mm);
  return u;
}

// Every face of the reach_motion box, on the default database where it differs
// from the reach box: the bound stays, one step inside stays, one step outside
// and far outside are clamped onto the reach_motion bound (not the reach one).
TEST(Validation, ReachMotionTargetsAreClampedToTheReachMotionGridBox) {
  const motion::MotionGrid* motion_grid = db().find_grid(wire::kReachMotionGridName);
  const motion::MotionGrid* pose_grid = db().find_grid(wire::kReachGridName);
  ASSERT_TRUE(motion_grid && pose_grid);
  ASSERT_EQ(motion_grid->grid.dimensions(), 3u);
  const char* names[3] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    const motion::GridAxis& box = motion_grid->grid.axis(static_cast<std::size_t>(axis));
    for (const int side : {-1, +1}) {
      SCOPED_TRACE(std::string("axis ") + names[axis] + (side < 0 ? " lower" : " upper") + " face");
      const std::int32_t far = side * 99'000;
      pb::ParameterUpdate u = reach_motion_at(axis, far);
      auto r = validate(&u);
      ASSERT_TRUE(r.ok()) << r.error;
      const std::int32_t bound = coordinate(u.reach_motion(), axis);
      // bound is the outermost wire value inside the reach_motion box (bound + side is outside).
      EXPECT_TRUE(in_axis(bound, box)) << bound;
      EXPECT_FALSE(in_axis(bound + side, box)) << bound;
      EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED,
                              std::string("reach_motion ") + names[axis] + " (grid 'reach_motion') = " +
                                  std::to_string(far) + " mm"));
      EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "clamped to " + std::to_string(bound)));
      // The reach grid's face is elsewhere: the old clamp would not give bound.
      pb::ParameterUpdate p = reach_pose_at(axis, far);
      ASSERT_TRUE(validate(&p).ok());
      EXPECT_NE(coordinate(p.reach_pose(), axis), bound) << "the default database's two boxes share this face";

      for (const std::int32_t inside : {bound, bound - side}) {
        u = reach_motion_at(axis, inside);
        r = validate(&u);
        ASSERT_TRUE(r.ok()) << r.error;
        EXPECT_EQ(coordinate(u.reach_motion(), axis), inside);
        EXPECT_TRUE(r.warnings.empty()) << r.warnings.front().message;
      }
      u = reach_motion_at(axis, bound + side);
      r = validate(&u);
      ASSERT_TRUE(r.ok()) << r.error;
      EXPECT_EQ(coordinate(u.reach_motion(), axis), bound);
      EXPECT_TRUE(r.modified());
    }
  }
}

TEST(Validation, ReachPoseTargetsAreClampedToTheReachGridBox) {
  const motion::GridAxis& x = db().find_grid(wire::kReachGridName)->grid.axis(0);
  pb::ParameterUpdate u = reach_pose_at(0, -99'000);
  const auto r = validate(&u);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(in_axis(u.reach_pose().x_mm(), x));
  EXPECT_FALSE(in_axis(u.reach_pose().x_mm() - 1, x));
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "reach_pose x (grid 'reach')"));
}

// The default database's grids with `name` replaced by grid `replacement`
// renamed to it (none: dropped).
motion::Database database_with(const char* name, const char* replacement) {
  std::vector<motion::MotionGrid> grids;
  for (const motion::MotionGrid& g : db().grids())
    if (g.name != name) grids.push_back(g);
  if (replacement) {
    grids.push_back(*db().find_grid(replacement));
    grids.back().name = name;
  }
  std::string error;
  auto built = motion::Database::Create(db().skeleton(), std::move(grids), &error);
  EXPECT_TRUE(built) << error;
  return std::move(*built);
}

TEST(Validation, ReachMotionWithoutAThreeDimensionalReachMotionGridIsAnError) {
  const std::string expected = "reach_motion: the database has no 3-dimensional 'reach_motion' grid";
  for (const char* replacement : {static_cast<const char*>(nullptr), wire::kWalkGridName}) {  // missing; 1-D
    SCOPED_TRACE(replacement ? "1-D grid named reach_motion" : "no grid named reach_motion");
    const motion::Database database = database_with(wire::kReachMotionGridName, replacement);
    pb::ParameterUpdate u = reach_motion_at(0, -200);
    EXPECT_EQ(server::validate_update(database, server::ServerConfig{}, 7, 100'000, &u).error, expected);
    pb::ParameterUpdate p = reach_pose_at(0, -200);  // the reach grid is still there
    EXPECT_TRUE(server::validate_update(database, server::ServerConfig{}, 7, 100'000, &p).ok());
  }
}

std::string write_error(const std::string& text) {
  pb::ParameterUpdate u;
  u.mutable_write()->set_text(text);
  u.mutable_write()->set_letter_height_mm(100);
  return validate(&u).error;
}

TEST(Validation, WriteTextOutsideTheAlphabetIsRejectedNamingTheCharacterAndIndex) {
  EXPECT_EQ(write_error("Hello! 42"), "write: character '!' at index 5 is not in the alphabet (A-Z, a-z, 0-9, space)");
  EXPECT_EQ(write_error("AB\\C"), "write: character '\\' at index 2 is not in the alphabet (A-Z, a-z, 0-9, space)");
  EXPECT_EQ(write_error("a\tb"), "write: character byte 0x09 at index 1 is not in the alphabet (A-Z, a-z, 0-9, space)");
  EXPECT_EQ(write_error("abc\x7f"), "write: character byte 0x7F at index 3 is not in the alphabet (A-Z, a-z, 0-9, space)");
  EXPECT_EQ(write_error("\xc3\xa9"), "write: character byte 0xC3 at index 0 is not in the alphabet (A-Z, a-z, 0-9, space)");
  EXPECT_EQ(write_error(std::string("hi\0", 3)),
            "write: character byte 0x00 at index 2 is not in the alphabet (A-Z, a-z, 0-9, space)");
}

TEST(Validation, WriteTextOfLettersDigitsAndSpacesIsAccepted) {
  EXPECT_EQ(write_error("hello world"), "");  // lower case, written as capitals
  EXPECT_EQ(write_error("ABCDEFGHIJKLMNOPQRSTUVWXYZ abcdefghijklmnopqrstuvwxyz 0123456789"), "");
  EXPECT_EQ(write_error("2026"), "");
  EXPECT_EQ(write_error("  x  "), "");  // leading and trailing spaces around a glyph
}

// writing::layout_text draws nothing for these, so a client could not prepare them.
TEST(Validation, WriteTextWithNothingToDrawIsRejected) {
  EXPECT_EQ(write_error(""), "write: empty text");
  EXPECT_EQ(write_error(" "), "write: the text has nothing to write (only spaces)");
  EXPECT_EQ(write_error("    "), "write: the text has nothing to write (only spaces)");
  const std::size_t limit = server::ServerConfig{}.max_text_length;
  EXPECT_EQ(write_error(std::string(limit, 'a')), "");
  EXPECT_NE(write_error(std::string(limit + 1, 'a')).find("exceeds"), std::string::npos);
}

TEST(Validation, TheServerOwnsTheAvatarIdAndTheStartTime) {
  pb::ParameterUpdate u;
  u.mutable_idle();
  u.set_avatar(99);
  u.set_start_ms(1);
  const auto r = validate(&u, 7);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(u.avatar(), 7u);
  EXPECT_TRUE(has_warning(r, pb::WARNING_AVATAR_ID_OVERWRITTEN, "99"));
  EXPECT_TRUE(has_warning(r, pb::WARNING_START_TIME_CLAMPED, "start_ms 1"));
  EXPECT_EQ(u.start_ms(), 100'000u - server::ServerConfig{}.max_start_lag_ms);
}

TEST(Validation, StructurallyWrongUpdatesAreRejected) {
  pb::ParameterUpdate none;
  EXPECT_NE(validate(&none).error.find("no parameter kind"), std::string::npos);
  pb::ParameterUpdate grid;
  grid.mutable_generic()->set_grid(9);
  EXPECT_NE(validate(&grid).error.find("grid 9"), std::string::npos);
}

// The server accepts exactly the texts a client's writing::layout_text draws
// (client/src/synthesis.cpp), so an accepted Write never fails to prepare.
TEST(Validation, WriteTextIsAcceptedExactlyWhenTheLayoutDrawsIt) {
  for (const std::string text : {"", " ", "   ", "A", " a ", "hello world", "2026", "HI!", "a\tb", "\x7f", "\xff",
                                 "a-b", "A.", "_"}) {
    SCOPED_TRACE("text '" + text + "'");
    std::string layout_error;
    const bool drawn = writing::layout_text(text, writing::Board{}, writing::LayoutOptions{}, &layout_error).has_value();
    const std::string server_error = write_error(text);
    EXPECT_EQ(server_error.empty(), drawn) << "server: " << server_error << "; layout: " << layout_error;
  }
}

}  // namespace
}  // namespace interpose::testing
