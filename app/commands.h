// The subcommands of `sfa`: each module folder declares the ones it owns in a header of its own (a lower folder
// never includes app/), app/main.cpp only adds them. A command does its work in its callback and throws
// std::exception on bad input: main prints "sfa: error: <message>" and exits non-zero.
#pragma once
#include "datagen/cli/commands.h"
#include "infer/commands.h"
#include "models/weights_cli.h"
#include "train/train_cli.h"

namespace CLI { class App; }

namespace sfa {
void add_info_command(CLI::App& app);  // app/info.cpp: build configuration, threads, SIMD
}  // namespace sfa
