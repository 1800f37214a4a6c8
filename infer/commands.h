// The `sfa` subcommands infer/ owns; app/main.cpp adds them. A command does its work in its callback and throws
// std::exception on bad input: main prints the message and exits non-zero.
#pragma once
namespace CLI { class App; }

namespace sfa {
void add_infer_command(CLI::App& app);  // infer_cli.cpp: the interaction-perception loop -> URDF
void add_demo_command(CLI::App& app);   // demo_cli.cpp: an unseen procedural object -> URDF with the shipped weights
void add_eval_command(CLI::App& app);   // eval_cli.cpp: every method on many objects -> the paper's tables
}  // namespace sfa
