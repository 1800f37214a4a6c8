// SHA-256 (FIPS 180-4) of a file's bytes, as lowercase hex: the checksum `sfa weights check` prints, the same
// value `sha256sum` gives.
#pragma once
#include <string>

namespace sfa::models {

// Throws std::runtime_error "<path>: cannot read" when the file cannot be opened or read.
std::string sha256_file(const std::string& path);
std::string sha256_hex(const std::string& bytes);

}  // namespace sfa::models
