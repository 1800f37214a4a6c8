// Whole-file text reads and atomic writes (temp file + rename: a reader, or a resumed run, never sees half a file).
#pragma once
#include <filesystem>
#include <string>

namespace sfa::core {

// Throws "<path>: cannot read" when the file is missing, unreadable or a directory.
std::string read_text(const std::filesystem::path& path);
// Writes `<path>.tmp`, then renames it over `path`; throws "<path>: cannot write" on failure.
void write_text_atomic(const std::filesystem::path& path, const std::string& text);

}  // namespace sfa::core
