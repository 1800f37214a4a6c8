#include "core/text_file.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "core/error.h"

namespace sfa::core {

std::string read_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path.string(), "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot read");
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) fail(path.string(), "cannot read");
  return buf.str();
}

void write_text_atomic(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) fail(path.string(), "cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(path.string(), "cannot write (" + ec.message() + ")");
}

}  // namespace sfa::core
