// Mutation test of the dataset reader: seeded byte sets and truncations of a small dataset file. Every case must
// be a clean exception, or a read that returns exactly the original values: since format version 2 every
// metadata block and every data chunk is checksummed, so no damage may change a value unnoticed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "datagen/dataset/reader.h"
#include "datagen/dataset/writer.h"
#include "small_dataset.h"
#include "tests/common/mutate.h"

namespace sfa::datagen::dataset {
namespace {

namespace fs = std::filesystem;

template <class T>
void put(std::ostringstream& o, const char* name, const std::vector<T>& v) {
  o << name << "[" << v.size() << "]";
  for (const T& x : v) o << " " << +x;
  o << "\n";
}

// Every value the reader returns, printed exactly (hexfloat), so any change shows.
std::string dump_everything(const fs::path& file) {
  DatasetReader r(file);
  std::ostringstream o;
  o << std::hexfloat;
  const DatasetHeader& h = r.header();
  o << "header " << h.format_version << " " << h.resolution << " " << h.grid_min[0] << " " << h.grid_min[1] << " "
    << h.grid_min[2] << " " << h.grid_extent << " " << h.num_points << " " << h.num_cameras << " " << h.num_steps
    << " " << h.hold_epsilon << "\nconfig [" << h.config_yaml << "]\ngit [" << h.git_revision << "]\n";
  for (size_t e = 0; e < r.num_episodes(); ++e) {
    const EpisodeRecord ep = r.read_episode(e);
    o << "episode " << r.episode_name(e) << " " << ep.object_id << " " << ep.category << " " << ep.source << " " << ep.split << " "
      << ep.seed << " " << ep.num_links << "\n";
    put(o, "type", ep.joint_type);
    put(o, "parent", ep.joint_parent_link);
    put(o, "child", ep.joint_child_link);
    put(o, "lower", ep.joint_lower);
    put(o, "upper", ep.joint_upper);
    put(o, "q", ep.q);
    put(o, "order", ep.discovery_order);
    for (const StepRecord& s : ep.steps) {
      put(o, "points", s.points);
      put(o, "link", s.link);
      put(o, "label", s.label);
      put(o, "vijk", s.voxels.ijk);
      put(o, "vfeat", s.voxels.features);
      put(o, "hijk", s.history.ijk);
      put(o, "hlabel", s.history.labels);
      put(o, "flow", s.flow);
      put(o, "hold", s.hold);
      put(o, "flow_all", s.flow_all);
      put(o, "push_flow", s.push_flow);
      put(o, "push_reversible", s.push_reversible);
      const MoveRecord& m = s.move;
      o << "move " << s.has_move << " " << m.joint << " " << m.link << " " << m.label << " " << m.joint_type << " "
        << m.first_move << " " << m.axis[0] << " " << m.axis[1] << " " << m.axis[2] << " " << m.pivot[0] << " "
        << m.pivot[1] << " " << m.pivot[2] << " " << m.amount << " " << m.q_before << " " << m.q_after << "\n";
    }
  }
  return o.str();
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DatasetMutation, DamageIsAnErrorOrChangesNothing) {
  const fs::path original = fs::temp_directory_path() / ("sfa_test_mutation_" + std::to_string(getpid()) + ".h5");
  const fs::path damaged = original.string() + ".damaged.h5";
  {
    DatasetHeader h = small_header();
    h.config_yaml = std::string(1500, '#') + "\nepisode: {steps: 1}\n";  // a real config's size
    DatasetWriter w(original, h);
    w.add_episode(episode_group_name(0), small_episode());
    w.add_episode(episode_group_name(1), small_episode());
    w.close();
  }
  const std::string bytes = read_bytes(original), expected = dump_everything(original);
  std::mt19937_64 rng(2026);
  int refused = 0, unchanged = 0, changed = 0;
  const int cases = 1200;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < cases; ++i) {
    // Half the byte sets in the first 8 KiB (superblock, root attributes, group headers), half anywhere.
    const sfa::testing::Mutation m = sfa::testing::mutate(bytes, rng, /*binary=*/true, i % 2 ? 8192 : 0);
    std::ofstream(damaged, std::ios::binary | std::ios::trunc) << m.text;
    try {
      const std::string got = dump_everything(damaged);
      ++unchanged;
      if (got != expected && ++changed <= 20) {
        // The kinds of value that changed (first word of each differing line: header, config, points, ...).
        std::istringstream a(expected), b(got);
        std::string la, lb, fields;
        while (std::getline(a, la) && std::getline(b, lb))
          if (la != lb) fields += " " + la.substr(0, la.find(' '));
        ADD_FAILURE() << "case " << i << " (" << m.description << ") changed values without an error:" << fields;
      }
    } catch (const std::runtime_error& e) {
      ++refused;
      if (std::string(e.what()).find(damaged.string()) == std::string::npos) {
        ADD_FAILURE() << "case " << i << " (" << m.description << "): message does not name the file: " << e.what();
        break;
      }
    } catch (const std::out_of_range& e) {
      ++refused;
    }
  }
  EXPECT_EQ(refused + unchanged, cases);
  EXPECT_EQ(changed, 0);
  EXPECT_GT(refused, cases / 2);
  // A hang ends at ctest's per-test timeout; the time is printed, not asserted (it depends on the machine's load).
  std::printf("%s: %.1f s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::printf("dataset mutations: %d refused, %d read (%d of them with changed values), of %d\n", refused, unchanged,
              changed, cases);
  fs::remove(original);
  fs::remove(damaged);
}

}  // namespace
}  // namespace sfa::datagen::dataset
