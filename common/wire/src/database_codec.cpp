#include "interpose/wire/database_codec.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <limits>

namespace interpose::wire {
namespace {

void set_vec(const motion::Vec3& v, pb::Vec3f* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}
motion::Vec3 get_vec(const pb::Vec3f& v) { return {v.x(), v.y(), v.z()}; }

template <typename Repeated>
std::vector<float> floats_of(const Repeated& repeated) {
  return std::vector<float>(repeated.begin(), repeated.end());
}

}  // namespace

pb::Database to_proto(const motion::Database& database, const DatabaseMetadata& metadata) {
  pb::Database out;
  out.set_format_version(kDatabaseFormatVersion);
  out.mutable_metadata()->set_name(metadata.name);
  out.mutable_metadata()->set_description(metadata.description);
  out.mutable_metadata()->set_source(metadata.source);
  pb::Skeleton* skeleton = out.mutable_skeleton();
  for (const motion::SegmentDef& s : database.skeleton().segments()) {
    pb::Segment* seg = skeleton->add_segments();
    seg->set_name(s.name);
    seg->set_parent(s.parent);
    seg->set_link(s.link == motion::LinkKind::kLine ? pb::LINK_LINE : pb::LINK_RIGID);
    set_vec(s.attach, seg->mutable_attach());
    seg->set_length(s.length);
    set_vec(s.rest_direction, seg->mutable_rest_direction());
  }
  for (const motion::SiteDef& s : database.skeleton().sites()) {
    pb::Site* site = skeleton->add_sites();
    site->set_name(s.name);
    site->set_segment(s.segment);
    set_vec(s.offset, site->mutable_offset());
  }
  for (const motion::MotionGrid& g : database.grids()) {
    pb::MotionGrid* grid = out.add_grids();
    grid->set_name(g.name);
    for (const std::string& p : g.parameter_names) grid->add_parameter_names(p);
    grid->set_parameter_site(g.parameter_site);
    for (const motion::GridAxis& a : g.grid.axes()) {
      pb::GridAxis* axis = grid->add_axes();
      axis->set_origin(a.origin);
      axis->set_spacing(a.spacing);
      axis->set_nodes(a.nodes);
    }
    grid->set_kind(static_cast<pb::MotionKind>(g.kind));
    grid->set_sample_count(g.sample_count);
    grid->mutable_durations()->Add(g.durations.begin(), g.durations.end());
    grid->mutable_key_times()->Add(g.key_times.begin(), g.key_times.end());
    for (const motion::Vec3& d : g.cycle_displacements) {
      grid->add_cycle_displacements(d.x);
      grid->add_cycle_displacements(d.y);
      grid->add_cycle_displacements(d.z);
    }
    grid->mutable_poses()->Add(g.poses.begin(), g.poses.end());
    for (const motion::Quat& q : g.cycle_rotations) {
      grid->add_cycle_rotations(q.x);
      grid->add_cycle_rotations(q.y);
      grid->add_cycle_rotations(q.z);
      grid->add_cycle_rotations(q.w);
    }
  }
  return out;
}

std::optional<motion::Database> from_proto(const pb::Database& message, std::string* error,
                                           DatabaseMetadata* metadata) {
  auto fail = [&](const std::string& why) -> std::optional<motion::Database> {
    if (error) *error = "database message: " + why;
    return std::nullopt;
  };
  if (message.format_version() != kDatabaseFormatVersion)
    return fail("format version " + std::to_string(message.format_version()) + ", this build reads version " +
                std::to_string(kDatabaseFormatVersion));
  std::vector<motion::SegmentDef> segments;
  for (const pb::Segment& s : message.skeleton().segments()) {
    if (s.link() != pb::LINK_RIGID && s.link() != pb::LINK_LINE)
      return fail("segment '" + s.name() + "' has unknown link kind " + std::to_string(s.link()));
    segments.push_back({s.name(), s.parent(), s.link() == pb::LINK_LINE ? motion::LinkKind::kLine : motion::LinkKind::kRigid,
                        get_vec(s.attach()), s.length(), get_vec(s.rest_direction())});
  }
  std::vector<motion::SiteDef> sites;
  for (const pb::Site& s : message.skeleton().sites()) sites.push_back({s.name(), s.segment(), get_vec(s.offset())});
  std::string why;
  auto skeleton = motion::Skeleton::Create(std::move(segments), std::move(sites), &why);
  if (!skeleton) return fail(why);

  std::vector<motion::MotionGrid> grids;
  for (int g = 0; g < message.grids_size(); ++g) {
    const pb::MotionGrid& in = message.grids(g);
    const std::string where = "grid " + std::to_string(g) + " '" + in.name() + "': ";
    std::vector<motion::GridAxis> axes;
    for (const pb::GridAxis& a : in.axes()) axes.push_back({a.origin(), a.spacing(), a.nodes()});
    auto grid = motion::RegularGrid::Create(axes, &why);
    if (!grid) return fail(where + why);
    if (in.kind() != pb::MOTION_STATIC_POSE && in.kind() != pb::MOTION_FINITE && in.kind() != pb::MOTION_CYCLE)
      return fail(where + "unknown motion kind " + std::to_string(in.kind()));
    if (in.cycle_displacements_size() % 3 != 0)
      return fail(where + "cycle_displacements must hold 3 floats per node");
    if (in.cycle_rotations_size() % 4 != 0) return fail(where + "cycle_rotations must hold 4 floats per node");
    motion::MotionGrid out{.name = in.name(),
                           .parameter_names = {in.parameter_names().begin(), in.parameter_names().end()},
                           .parameter_site = in.parameter_site(),
                           .grid = *grid,
                           .kind = static_cast<motion::MotionKind>(in.kind()),
                           .sample_count = in.sample_count(),
                           .durations = floats_of(in.durations()),
                           .key_times = floats_of(in.key_times()),
                           .cycle_displacements = {},
                           .poses = floats_of(in.poses())};
    for (int i = 0; i + 2 < in.cycle_displacements_size(); i += 3)
      out.cycle_displacements.emplace_back(in.cycle_displacements(i), in.cycle_displacements(i + 1),
                                           in.cycle_displacements(i + 2));
    for (int i = 0; i + 3 < in.cycle_rotations_size(); i += 4)  // glm::quat(w, x, y, z)
      out.cycle_rotations.emplace_back(in.cycle_rotations(i + 3), in.cycle_rotations(i), in.cycle_rotations(i + 1),
                                       in.cycle_rotations(i + 2));
    grids.push_back(std::move(out));
  }
  auto database = motion::Database::Create(std::move(*skeleton), std::move(grids), &why);
  if (!database) return fail(why);
  if (metadata) {
    metadata->name = message.metadata().name();
    metadata->description = message.metadata().description();
    metadata->source = message.metadata().source();
  }
  return database;
}

std::string serialize_database(const motion::Database& database, const DatabaseMetadata& metadata) {
  const pb::Database message = to_proto(database, metadata);
  std::string out;
  {
    google::protobuf::io::StringOutputStream stream(&out);
    google::protobuf::io::CodedOutputStream coded(&stream);
    coded.SetSerializationDeterministic(true);
    message.SerializeToCodedStream(&coded);
  }
  return out;
}

std::optional<motion::Database> parse_database(std::string_view bytes, std::string* error,
                                               DatabaseMetadata* metadata) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    if (error) *error = "database of " + std::to_string(bytes.size()) + " bytes exceeds protobuf's 2 GiB limit";
    return std::nullopt;
  }
  pb::Database message;
  if (!message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    if (error) *error = "database bytes (" + std::to_string(bytes.size()) + ") are not a valid pb.Database";
    return std::nullopt;
  }
  return from_proto(message, error, metadata);
}

}  // namespace interpose::wire
