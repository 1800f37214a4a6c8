// The `sfa` subcommands datagen/ owns; app/main.cpp adds them. A command does its work in its callback and
// throws std::exception on bad input: main prints the message and exits non-zero.
#pragma once
namespace CLI { class App; }

namespace sfa {
void add_objects_command(CLI::App& app);  // objects_cli.cpp: procedural objects (generate, categories)
void add_inspect_command(CLI::App& app);  // inspect_cli.cpp: PNG of an object at three joint states
void add_datagen_command(CLI::App& app);  // datagen_cli.cpp: episodes -> HDF5 dataset
void add_dataset_command(CLI::App& app);  // dataset_cli.cpp: dataset info / check
}  // namespace sfa
