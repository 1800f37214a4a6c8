#include "datagen/objects/bounded_file.h"

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace sfa::datagen {

void check_file_size(const std::filesystem::path& file, uintmax_t max_bytes, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw std::runtime_error(file.string() + ": " + what + " not found");
  if (!std::filesystem::is_regular_file(file, ec))
    throw std::runtime_error(file.string() + ": " + what + " is not a regular file");
  const uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) throw std::runtime_error(file.string() + ": cannot read (" + ec.message() + ")");
  if (size > max_bytes)
    throw std::runtime_error(file.string() + ": " + what + " is " + std::to_string(size) + " bytes, over the limit of " +
                             std::to_string(max_bytes));
}

std::string read_bounded_file(const std::filesystem::path& file, uintmax_t max_bytes, const std::string& what) {
  check_file_size(file, max_bytes, what);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::string text;
  text.resize(std::filesystem::file_size(file));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));  // the file may have shrunk since
  return text;
}

}  // namespace sfa::datagen
