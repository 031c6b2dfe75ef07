// Server-side validation of parameter updates (validation.h), one case per
// rule, on the embedded default database.
#include <gtest/gtest.h>

#include "default_database.h"
#include "interpose/server/validation.h"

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

TEST(Validation, ReachTargetsOutsideTheGridAreClampedIntoIt) {
  pb::ParameterUpdate u;
  u.mutable_reach_motion()->set_x_mm(-99'000);
  u.mutable_reach_motion()->set_y_mm(1200);
  const auto r = validate(&u);
  ASSERT_TRUE(r.ok()) << r.error;
  const motion::GridAxis& x = db().find_grid("reach")->grid.axis(0);
  EXPECT_GE(static_cast<float>(u.reach_motion().x_mm()) / 1000.0f, x.origin);
  EXPECT_TRUE(has_warning(r, pb::WARNING_PARAMETER_CLAMPED, "reach_motion x"));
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
  pb::ParameterUpdate text;
  text.mutable_write()->set_text(std::string("hi\x01", 3));
  EXPECT_NE(validate(&text).error.find("printable"), std::string::npos);
  pb::ParameterUpdate grid;
  grid.mutable_generic()->set_grid(9);
  EXPECT_NE(validate(&grid).error.find("grid 9"), std::string::npos);
}

}  // namespace
}  // namespace interpose::testing
