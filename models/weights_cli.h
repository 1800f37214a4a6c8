// The `sfa weights` subcommand models/ owns (weights_cli.cpp); app/main.cpp adds it.
#pragma once
namespace CLI { class App; }

namespace sfa {
void add_weights_command(CLI::App& app);  // sfa weights check [DIR]
}  // namespace sfa
