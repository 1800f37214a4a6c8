// `sfa inspect OBJECT_DIR --out inspect.png [--size 256]`: render an object at closed / half-open / open joint
// states into one PNG (layout in datagen/observe/inspect_image.h) and print its links, joints and how many
// fused-cloud points each link got per state, so a missing or mislabelled part shows up in text as well.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "datagen/cli/commands.h"
#include "datagen/cli/whole_number_range.h"
#include "datagen/objects/load_object.h"
#include "datagen/observe/inspect_image.h"
#include "core/image.h"

namespace sfa {
namespace {

const char* joint_type_name(const datagen::Joint& j) {
  if (j.type == datagen::JointType::Fixed) return "fixed";
  if (j.type == datagen::JointType::Prismatic) return "prismatic";
  return j.continuous ? "continuous" : "revolute";
}

void inspect(const std::string& object_dir, const std::string& out, int size) {
  const datagen::ArticulatedObject obj = datagen::load_object(object_dir);
  const datagen::InspectImage picture = datagen::make_inspect_image(obj, size);
  core::write_png(out, picture.image);

  std::printf("object %s (%s, %s): %zu links, %zu joints, %zu movable\n", obj.id.c_str(), obj.category.c_str(),
              obj.source.c_str(), obj.links.size(), obj.joints.size(), obj.movable_joints().size());
  for (size_t j = 0; j < obj.joints.size(); ++j) {
    const datagen::Joint& joint = obj.joints[j];
    std::printf("  joint %zu %-10s %s -> %s", j, joint_type_name(joint), obj.links[joint.parent_link].name.c_str(),
                obj.links[joint.child_link].name.c_str());
    if (joint.movable())
      std::printf("  limits [%.3f, %.3f]  closed/half/open q = %.3f / %.3f / %.3f", joint.lower, joint.upper,
                  picture.states[0].q[j], picture.states[1].q[j], picture.states[2].q[j]);
    std::printf("\n");
  }
  std::printf("  fused-cloud points per link (closed / half-open / open):\n");
  for (size_t l = 0; l < obj.links.size(); ++l)
    std::printf("    link %zu %-16s %7d / %7d / %7d%s\n", l, obj.links[l].name.c_str(), picture.states[0].link_pixels[l],
                picture.states[1].link_pixels[l], picture.states[2].link_pixels[l],
                obj.links[l].visual.faces.empty() ? "  (no visual mesh)" : "");
  std::printf("rows: closed, half-open, open; columns: camera %d RGB, camera %d RGB, fused cloud by link (grey = base)\n",
              picture.cameras[0], picture.cameras[1]);
  std::printf("wrote %s (%dx%d)\n", out.c_str(), picture.image.width, picture.image.height);
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect",
                                 "Render an object at closed / half-open / open joint states and its fused point "
                                 "cloud coloured by link into one PNG");
  auto object_dir = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>("inspect.png");
  auto size = std::make_shared<int>(256);
  cmd->add_option("object_dir", *object_dir, "PartNet-Mobility-layout object folder (mobility.urdf, textured_objs/)")
      ->required();
  cmd->add_option("--out", *out, "PNG to write")->capture_default_str();
  cmd->add_option("--size", *size, "pixels per tile (the image is a 3x3 grid of tiles), 16..1024")
      ->capture_default_str()
      ->check(whole_number_range(16, 1024));
  cmd->callback([=] { inspect(*object_dir, *out, *size); });
}

}  // namespace sfa
