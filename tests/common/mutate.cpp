#include "tests/common/mutate.h"

#include <algorithm>
#include <vector>

namespace sfa::testing {

namespace {

const std::vector<std::string>& hostile_tokens() {
  static const std::vector<std::string> tokens = {
      "nan", " nan", "inf", " -inf", "1e400", "-1e300", " 1e300", "0", " 0 ", "-", "../", "../../../../etc/passwd",
      "/etc/passwd", "99999999999999999999", "-99999999999999999999", " -1", "\"", "'", "<", ">", "/>", "</a>",
      "<!--", "\n", "\r\n", "#", "/", "//", "f 1 2 99999\n", "v 1\n", "v nan nan nan\n", "mtllib ../../x.mtl\n",
      "map_Kd /etc/hostname\n", std::string(1, '\0'), "\xff\xfe", std::string(300, 'x')};
  return tokens;
}

// XML elements, JSON / YAML flow sequences or YAML block mappings nested `levels` deep.
std::string deep_nesting(size_t levels, size_t style) {
  std::string s;
  if (style == 0) {
    for (size_t i = 0; i < levels; ++i) s += "<a>";
    for (size_t i = 0; i < levels; ++i) s += "</a>";
  } else if (style == 1) {
    s = std::string(levels, '[') + std::string(levels, ']');
  } else {
    for (size_t i = 0; i < std::min<size_t>(levels, 2500); ++i) s += "\n" + std::string(i, ' ') + "a:";
  }
  return s;
}

// [begin, end) of the line containing byte `at`.
std::pair<size_t, size_t> line_around(const std::string& s, size_t at) {
  const size_t begin = at == 0 ? 0 : s.rfind('\n', at - 1) + 1;  // npos + 1 == 0
  size_t end = s.find('\n', at);
  end = end == std::string::npos ? s.size() : end + 1;
  return {begin, end};
}

}  // namespace

Mutation mutate(const std::string& original, std::mt19937_64& rng, bool binary, size_t first_bytes) {
  Mutation m{MutationKind::SetBytes, original, ""};
  const size_t n = original.size();
  auto uniform = [&](size_t lo, size_t hi) { return std::uniform_int_distribution<size_t>(lo, hi)(rng); };
  const int kinds = binary ? 2 : 5;
  m.kind = static_cast<MutationKind>(uniform(0, kinds - 1));
  if (n == 0) m.kind = MutationKind::InsertToken;
  switch (m.kind) {
    case MutationKind::SetBytes: {
      const size_t count = uniform(1, 4);
      const size_t range = first_bytes ? std::min(first_bytes, n) : n;
      m.description = "set";
      for (size_t i = 0; i < count; ++i) {
        const size_t at = uniform(0, range - 1);
        m.text[at] = static_cast<char>(uniform(0, 255));
        m.description += " byte " + std::to_string(at);
      }
      break;
    }
    case MutationKind::Truncate: {
      const size_t at = uniform(0, n - 1);
      m.text.resize(at);
      m.description = "truncated to " + std::to_string(at) + " bytes";
      break;
    }
    case MutationKind::DeleteLine: {
      const auto [b, e] = line_around(original, uniform(0, n - 1));
      m.text.erase(b, e - b);
      m.description = "deleted the line at bytes " + std::to_string(b) + ".." + std::to_string(e);
      break;
    }
    case MutationKind::DuplicateLine: {
      const auto [b, e] = line_around(original, uniform(0, n - 1));
      m.text.insert(b, original.substr(b, e - b));
      m.description = "duplicated the line at bytes " + std::to_string(b) + ".." + std::to_string(e);
      break;
    }
    case MutationKind::InsertToken: {
      const auto& tokens = hostile_tokens();
      const size_t pick = uniform(0, tokens.size());  // == size: deep nesting
      const std::string token = pick < tokens.size() ? tokens[pick] : deep_nesting(uniform(100, 60000), uniform(0, 2));
      const size_t at = uniform(0, n);
      m.text.insert(at, token);
      m.description = "inserted " + (pick < tokens.size() ? "'" + token.substr(0, 40) + "'" : "deep nesting") +
                      " at byte " + std::to_string(at);
      break;
    }
  }
  return m;
}

}  // namespace sfa::testing
