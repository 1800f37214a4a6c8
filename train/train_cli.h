// The `sfa train` subcommand train/ owns (train_cli.cpp); app/main.cpp adds it.
#pragma once
namespace CLI { class App; }

namespace sfa {
void add_train_command(CLI::App& app);  // sfa train action|aggregation|joint
}  // namespace sfa
