// Each module folder defines the subcommands it owns in a `<folder>/cli_*.cpp` and declares the function
// that adds them here; app/main.cpp only calls these. A command does its work in its callback and throws
// std::exception on bad input: main prints the message and exits non-zero.
#pragma once
namespace CLI { class App; }

namespace sfa {
void add_info_command(CLI::App& app);   // app/info.cpp: build configuration, threads, SIMD
void add_objects_command(CLI::App& app);  // datagen/cli/objects_cli.cpp: procedural objects (generate, categories)
void add_inspect_command(CLI::App& app);  // datagen/cli/inspect_cli.cpp: PNG of an object at three joint states
void add_datagen_command(CLI::App& app);  // datagen/cli/datagen_cli.cpp: episodes -> HDF5 dataset
void add_dataset_command(CLI::App& app);  // datagen/cli/dataset_cli.cpp: dataset info / check
void add_train_command(CLI::App& app);  // train/train_cli.cpp: sfa train action|aggregation|joint
}  // namespace sfa
