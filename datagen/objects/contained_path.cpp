#include "datagen/objects/contained_path.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

namespace sfa::datagen {

namespace fs = std::filesystem;

namespace {

fs::path canonical_or_throw(const fs::path& p, const fs::path& named_by) {
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  if (ec) throw std::runtime_error(named_by.string() + ": cannot resolve '" + p.string() + "': " + ec.message());
  return c;
}

// Component-wise prefix test on canonical paths ("/a/bc" is not inside "/a/b").
bool is_inside(const fs::path& p, const fs::path& root) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q) {
    if (r->empty()) continue;  // trailing separator of a root
    if (q == p.end() || *q != *r) return false;
  }
  return true;
}

}  // namespace

ContainedPaths::ContainedPaths(const fs::path& object_dir) {
  roots_.push_back(canonical_or_throw(object_dir, object_dir));
  const char* extra = std::getenv(kMeshDirsVariable);
  if (!extra) return;
  const std::string list = extra;
  for (size_t start = 0; start <= list.size();) {
    const size_t end = std::min(list.find(':', start), list.size());
    const std::string dir = list.substr(start, end - start);
    if (!dir.empty()) roots_.push_back(canonical_or_throw(dir, kMeshDirsVariable));
    start = end + 1;
  }
}

fs::path ContainedPaths::resolve(const fs::path& base, const std::string& reference, const fs::path& referencing_file,
                                 const std::string& what) const {
  std::string name = reference;
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  if (name.empty()) throw std::runtime_error(referencing_file.string() + ": " + what + " has an empty file name");
  const fs::path written(name);
  const fs::path resolved = canonical_or_throw(written.is_absolute() ? written : base / written, referencing_file);
  for (const fs::path& root : roots_)
    if (is_inside(resolved, root)) return resolved;
  throw std::runtime_error(referencing_file.string() + ": " + what + " '" + reference + "' resolves to " +
                           resolved.string() + ", outside the object folder " + roots_[0].string() +
                           " (a shared mesh folder can be allowed with " + kMeshDirsVariable + "=DIR)");
}

}  // namespace sfa::datagen
