// Reads a whole untrusted file into memory after checking its size, so a huge or endless file (a FIFO, a
// multi-GB "mesh") is one clear error instead of an allocation failure or a hang.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

namespace sfa::datagen {

inline constexpr uintmax_t kMaxUrdfBytes = 8ull << 20;    // PartNet-Mobility URDFs are < 100 KB
inline constexpr uintmax_t kMaxObjBytes = 512ull << 20;   // the largest PartNet-Mobility OBJs are tens of MB
inline constexpr uintmax_t kMaxMtlBytes = 16ull << 20;
inline constexpr uintmax_t kMaxTextureBytes = 256ull << 20;

// Throws std::runtime_error "<file>: not a regular file" / "<file>: <what> is N bytes, over the limit of M" /
// "<file>: cannot read".
std::string read_bounded_file(const std::filesystem::path& file, uintmax_t max_bytes, const std::string& what);

// The size check alone (for files a library opens itself, e.g. texture images).
void check_file_size(const std::filesystem::path& file, uintmax_t max_bytes, const std::string& what);

}  // namespace sfa::datagen
