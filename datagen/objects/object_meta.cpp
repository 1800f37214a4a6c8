#include "datagen/objects/object_meta.h"

#include <cctype>
#include <stdexcept>

#include "datagen/objects/bounded_file.h"

namespace sfa::datagen {

namespace {

constexpr int kMaxJsonNesting = 64;
constexpr uintmax_t kMaxMetaJsonBytes = 1u << 20;  // PartNet-Mobility's meta.json files are < 1 KB

struct Scanner {
  const std::string& s;
  const std::string& file;
  size_t i = 0;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file + ": malformed JSON: " + what + " at offset " + std::to_string(i));
  }
  void skip_ws() { while (i < s.size() && std::isspace((unsigned char)s[i])) ++i; }
  char peek() { skip_ws(); if (i >= s.size()) fail("unexpected end"); return s[i]; }
  void expect(char c) { if (peek() != c) fail(std::string("expected '") + c + "'"); ++i; }

  std::string string() {
    expect('"');
    std::string out;
    while (true) {
      if (i >= s.size()) fail("unterminated string");
      char c = s[i++];
      if (c == '"') return out;
      if (c != '\\') { out += c; continue; }
      if (i >= s.size()) fail("unterminated escape");
      char e = s[i++];
      switch (e) {
        case '"': case '\\': case '/': out += e; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': out += "\\u"; break;  // kept verbatim: category names are ASCII
        default: fail("bad escape");
      }
    }
  }
  // Skips any JSON value (used for values of keys we do not read). Recursive, so nesting is bounded: a file of
  // a million '[' would otherwise overflow the stack.
  void skip_value(int depth = 0) {
    char c = peek();
    if (c == '"') { string(); return; }
    if (c == '{' || c == '[') {
      if (depth >= kMaxJsonNesting) fail("nested deeper than " + std::to_string(kMaxJsonNesting) + " levels");
      const char close = c == '{' ? '}' : ']';
      ++i;
      if (peek() == close) { ++i; return; }
      while (true) {
        if (close == '}') { string(); expect(':'); }
        skip_value(depth + 1);
        if (peek() == ',') { ++i; continue; }
        expect(close);
        return;
      }
    }
    const size_t start = i;
    while (i < s.size() && (std::isalnum((unsigned char)s[i]) || s[i] == '-' || s[i] == '+' || s[i] == '.')) ++i;
    if (i == start) fail("unexpected character");
  }
};

}  // namespace

std::optional<std::string> json_string_value(const std::string& json, const std::string& key,
                                             const std::string& file_for_errors) {
  Scanner sc{json, file_for_errors};
  sc.expect('{');
  std::optional<std::string> found;
  if (sc.peek() == '}') return found;
  while (true) {
    std::string k = sc.string();
    sc.expect(':');
    if (k == key) {
      if (sc.peek() != '"') sc.fail("value of \"" + key + "\" is not a string");
      found = sc.string();
    } else {
      sc.skip_value();
    }
    if (sc.peek() == ',') { ++sc.i; continue; }
    sc.expect('}');
    return found;
  }
}

ObjectMeta read_object_meta(const std::filesystem::path& meta_json) {
  ObjectMeta meta;
  if (!std::filesystem::exists(meta_json)) return meta;
  const std::string text = read_bounded_file(meta_json, kMaxMetaJsonBytes, "meta.json"), file = meta_json.string();
  if (auto cat = json_string_value(text, "model_cat", file)) meta.category = *cat;
  if (auto src = json_string_value(text, "source", file)) meta.source = *src;
  return meta;
}

}  // namespace sfa::datagen
