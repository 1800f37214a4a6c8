#include "datagen/objects/obj_text_check.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "datagen/objects/strict_number.h"

namespace sfa::datagen {

namespace {

// Whitespace-separated tokens of one line, comments ('#' to the end) dropped.
std::vector<std::string_view> tokens_of(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\v' || line[i] == '\f')) ++i;
    if (i >= line.size() || line[i] == '#') break;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' && line[i] != '\v' && line[i] != '\f' &&
           line[i] != '#')
      ++i;
    out.push_back(line.substr(start, i - start));
  }
  return out;
}

// Calls `visit(line_number, tokens)` for every non-empty line.
template <class F>
void for_each_line(const std::string& text, F&& visit) {
  const std::string_view all(text);
  size_t start = 0;
  for (size_t line = 1; start <= all.size(); ++line) {
    size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    const std::vector<std::string_view> tokens = tokens_of(all.substr(start, end - start));
    if (!tokens.empty()) visit(line, tokens);
    start = end + 1;
  }
}

[[noreturn]] void fail_at(const std::filesystem::path& file, size_t line, const std::string& what) {
  throw std::runtime_error(file.string() + ": line " + std::to_string(line) + ": " + what);
}

void check_numbers(const std::vector<std::string_view>& t, size_t line, const std::filesystem::path& file,
                   double max_abs) {
  for (size_t i = 1; i < t.size(); ++i) {
    const auto v = parse_finite_double(t[i]);
    if (!v) fail_at(file, line, "'" + std::string(t[0]) + "': '" + std::string(t[i]) + "' is not a finite number");
    if (std::abs(*v) > max_abs)
      fail_at(file, line, "'" + std::string(t[0]) + "': " + std::string(t[i]) + " is out of range (|x| > " +
                              std::to_string(max_abs) + ")");
  }
}

}  // namespace

void check_obj_text(const std::string& text, const std::filesystem::path& file) {
  // Totals first: a positive index may refer to an element defined further down.
  std::array<int64_t, 3> total{0, 0, 0};  // v, vt, vn
  for_each_line(text, [&](size_t, const std::vector<std::string_view>& t) {
    if (t[0] == "v") ++total[0];
    else if (t[0] == "vt") ++total[1];
    else if (t[0] == "vn") ++total[2];
  });
  static const char* kKind[3] = {"vertex", "texture coordinate", "normal"};
  static const char* kKinds[3] = {"vertices", "texture coordinates", "normals"};
  std::array<int64_t, 3> so_far{0, 0, 0};
  for_each_line(text, [&](size_t line, const std::vector<std::string_view>& t) {
    const std::string_view key = t[0];
    const size_t n = t.size() - 1;
    if (key == "v") {
      if (n != 3 && n != 4 && n != 6 && n != 7)
        fail_at(file, line, "vertex has " + std::to_string(n) + " numbers (expected x y z [w] or x y z r g b)");
      check_numbers(t, line, file, kMaxObjCoordinate);
      ++so_far[0];
    } else if (key == "vt") {
      if (n < 1 || n > 3) fail_at(file, line, "texture coordinate has " + std::to_string(n) + " numbers (expected 1-3)");
      check_numbers(t, line, file, kMaxObjCoordinate);
      ++so_far[1];
    } else if (key == "vn") {
      if (n != 3) fail_at(file, line, "normal has " + std::to_string(n) + " numbers (expected 3)");
      check_numbers(t, line, file, kMaxObjCoordinate);
      ++so_far[2];
    } else if (key == "f" || key == "l" || key == "p") {
      const size_t min_corners = key == "f" ? 3 : key == "l" ? 2 : 1;
      if (n < min_corners)
        fail_at(file, line, "'" + std::string(key) + "' has " + std::to_string(n) + " corners (at least " +
                                std::to_string(min_corners) + ")");
      for (size_t c = 1; c <= n; ++c) {
        const std::string_view corner = t[c];
        size_t field_start = 0;
        for (int field = 0; field < 3 && field_start <= corner.size(); ++field) {
          size_t slash = corner.find('/', field_start);
          if (slash == std::string_view::npos) slash = corner.size();
          const std::string_view index = corner.substr(field_start, slash - field_start);
          field_start = slash + 1;
          if (index.empty() && field > 0) continue;  // "v//vn"
          const auto i = parse_int64(index);
          if (!i || *i == 0 || *i > total[field] || (*i < 0 && -*i > so_far[field]))
            fail_at(file, line, "'" + std::string(key) + "' corner '" + std::string(corner) + "': " + kKind[field] +
                                    " index '" + std::string(index) + "' does not refer to one of the " +
                                    std::to_string(i && *i < 0 ? so_far[field] : total[field]) + " " +
                                    kKinds[field] + " of the file");
          if (slash == corner.size()) break;
          if (field == 2) fail_at(file, line, "corner '" + std::string(corner) + "' has more than 3 indices");
        }
      }
    }
  });
}

void check_mtl_text(const std::string& text, const std::filesystem::path& file) {
  for_each_line(text, [&](size_t line, const std::vector<std::string_view>& t) {
    const std::string_view key = t[0];
    const size_t n = t.size() - 1;
    if (key == "Kd" || key == "Ka" || key == "Ks" || key == "Ke" || key == "Tf") {
      if (n == 0) fail_at(file, line, "'" + std::string(key) + "' has no value");
      if (t[1] == "spectral" || t[1] == "xyz") return;  // other colour forms: tinyobjloader ignores them
      if (n != 1 && n != 3) fail_at(file, line, "'" + std::string(key) + "' has " + std::to_string(n) + " numbers (expected 1 or 3)");
      check_numbers(t, line, file, 1e9);
    } else if (key == "d" || key == "Tr" || key == "Ns" || key == "Ni") {
      if (n != 1) fail_at(file, line, "'" + std::string(key) + "' has " + std::to_string(n) + " numbers (expected 1)");
      check_numbers(t, line, file, 1e9);
    }
  });
}

}  // namespace sfa::datagen
