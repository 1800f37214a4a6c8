// sfa: one executable, git-style subcommands (`sfa <cmd> --help`).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <new>
#include <string>

#include "app/commands.h"

namespace {

// std::filesystem reports "filesystem error: cannot create directories: Permission denied [/x/y]"; sfa's errors
// read "<file>: <what is wrong>".
std::string describe(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ", reason = ": " + e.code().message();
  std::string operation;
  if (what.rfind(prefix, 0) == 0) {
    const size_t end = what.find(reason, prefix.size());
    if (end != std::string::npos) operation = what.substr(prefix.size(), end - prefix.size());
  }
  std::string msg = e.path1().empty() ? std::string("filesystem") : e.path1().string();
  msg += ": " + e.code().message();
  if (!operation.empty()) msg += " (" + operation + (e.path2().empty() ? "" : " to " + e.path2().string()) + ")";
  return msg;
}

// CLI11's parse errors as one line: "sfa: error: <what> (see `sfa [cmd] --help`)".
int report_parse_error(const CLI::App& app, const CLI::ParseError& e) {
  std::string what = e.what();
  while (!what.empty() && (what.back() == '\n' || what.back() == ' ')) what.pop_back();
  for (char& c : what)
    if (c == '\n') c = ' ';
  std::string help = "sfa";
  for (const CLI::App* sub = &app; !sub->get_subcommands().empty();) {
    sub = sub->get_subcommands().front();
    help += " " + sub->get_name();
  }
  std::fprintf(stderr, "sfa: error: %s (see `%s --help`)\n", what.c_str(), help.c_str());
  return e.get_exit_code() != 0 ? e.get_exit_code() : 1;
}

constexpr const char* kOutOfMemory =
    "out of memory (an input or option asks for more memory than this machine has: check size / count options and "
    "the input files)";

// An exception that cannot reach main (thrown inside an OpenMP region or a noexcept function) ends in
// std::terminate: report it in sfa's format instead of "terminate called after throwing ...".
[[noreturn]] void report_terminate() {
  if (const std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      std::fprintf(stderr, "sfa: error: %s\n", kOutOfMemory);
    } catch (const std::exception& x) {
      std::fprintf(stderr, "sfa: error: %s\n", x.what());
    } catch (...) {
      std::fprintf(stderr, "sfa: error: unknown exception\n");
    }
  } else {
    std::fprintf(stderr, "sfa: error: internal error (std::terminate without an exception)\n");
  }
  std::fflush(stderr);
  std::_Exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(report_terminate);
  CLI::App app{"sfa — Structure from Action: interact with an articulated object, infer its parts and joints, "
               "write a URDF"};
  app.set_version_flag("--version", std::string("sfa ") + SFA_VERSION + " (git " + SFA_GIT_REV + ")");
  // At most one subcommand; an unknown word is then reported by name ("not expected: frobnicate") instead of
  // CLI11's generic "a subcommand is required", and no word at all prints the help with a non-zero exit.
  app.require_subcommand(0, 1);
  sfa::add_info_command(app);
  sfa::add_objects_command(app);
  sfa::add_inspect_command(app);
  sfa::add_datagen_command(app);
  sfa::add_dataset_command(app);
  sfa::add_train_command(app);
  sfa::add_infer_command(app);
  sfa::add_demo_command(app);
  sfa::add_eval_command(app);
  sfa::add_weights_command(app);
  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::fprintf(stderr, "%s\nsfa: error: no command given (see the list above)\n", app.help().c_str());
      return 1;
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sfa: error: %s\n", kOutOfMemory);
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    std::fprintf(stderr, "sfa: error: %s\n", describe(e).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sfa: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
