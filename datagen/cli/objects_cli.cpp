// `sfa objects categories` and `sfa objects generate`: the procedural object generator on the command line.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>

#include "datagen/cli/commands.h"
#include "datagen/cli/whole_number_range.h"
#include "datagen/procedural/categories.h"
#include "datagen/procedural/writer.h"

namespace sfa {
namespace {

std::string joint_word(datagen::JointType j) {
  return j == datagen::JointType::Revolute ? "revolute" : j == datagen::JointType::Prismatic ? "prismatic" : "fixed";
}

void print_categories() {
  using namespace datagen::procedural;
  std::printf("%-17s %-7s %-6s %s\n", "category", "split", "parts", "movable parts (joint type)");
  for (const CategoryInfo& c : categories()) {
    std::string parts;
    for (const PartKind& p : c.parts) parts += (parts.empty() ? "" : ", ") + p.semantic + ": " + joint_word(p.joint);
    const std::string count = c.min_parts == c.max_parts ? std::to_string(c.min_parts)
                                                         : std::to_string(c.min_parts) + "-" + std::to_string(c.max_parts);
    std::printf("%-17s %-7s %-6s %s\n", c.name.c_str(), split_name(c.split), count.c_str(), parts.c_str());
    std::printf("%-17s %-7s %-6s   %s\n", "", "", "", c.structure.c_str());
  }
}

struct GenerateOptions {
  std::string category, split, out;
  int count = 1;
  uint64_t seed = 0;
  bool overwrite = false;
};

void generate(const GenerateOptions& o) {
  using namespace datagen::procedural;
  if (o.category.empty() == o.split.empty())
    throw std::invalid_argument("sfa objects generate: give exactly one of --category NAME or --split train|unseen|all");
  if (o.count < 1) throw std::invalid_argument("sfa objects generate: --count must be >= 1");
  const std::vector<const CategoryInfo*> cats =
      o.category.empty() ? categories_of_split(o.split) : std::vector<const CategoryInfo*>{&find_category(o.category)};
  std::filesystem::create_directories(o.out);
  const int total = o.count * (int)cats.size();
  int done = 0;
  for (const CategoryInfo* c : cats)
    for (int i = 0; i < o.count; ++i) {
      // Object i of a run with --seed S has seed S + i: runs with overlapping seed ranges give identical objects.
      const uint64_t seed = o.seed + (uint64_t)i;
      const auto final_dir = std::filesystem::path(o.out) / object_folder_name(c->name, seed);
      if (std::filesystem::exists(final_dir) && !o.overwrite) {  // resuming an interrupted run
        std::printf("[%d/%d] %s exists, kept (--overwrite replaces it)\n", ++done, total, final_dir.c_str());
        continue;
      }
      const Blueprint bp = generate_blueprint(c->name, seed);
      std::string joints;
      for (size_t l = 1; l < bp.links.size(); ++l)
        joints += (l > 1 ? " " : "") + bp.links[l].semantic + ":" + joint_word(bp.links[l].joint);
      write_object_folder(bp, o.out, o.overwrite);
      std::printf("[%d/%d] %s  %d movable: %s\n", ++done, total, final_dir.c_str(), bp.movable_count(), joints.c_str());
      std::fflush(stdout);
    }
}

}  // namespace

void add_objects_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("objects", "Procedural articulated objects of the 17 paper categories");
  cmd->require_subcommand(1);
  cmd->add_subcommand("categories", "List the categories with their split and movable parts")->callback(print_categories);
  auto* gen = cmd->add_subcommand("generate", "Write procedural objects as PartNet-Mobility-layout folders");
  static GenerateOptions opts;
  gen->add_option("--category", opts.category, "One category (see `sfa objects categories`)");
  gen->add_option("--split", opts.split, "train | unseen | all: --count objects of every category of the split");
  gen->add_option("--count", opts.count, "Objects per category, 1..10000")->default_val(1)->check(whole_number_range(1, 1e4));
  gen->add_option("--seed", opts.seed, "Seed of the first object; object i gets seed + i")
      ->default_val(0)
      ->check(whole_number_range(0, 18446744073709551615.0L));
  gen->add_option("--out", opts.out, "Output folder (created)")->required();
  gen->add_flag("--overwrite", opts.overwrite, "Replace existing object folders instead of keeping them");
  gen->callback([] { generate(opts); });
}

}  // namespace sfa
