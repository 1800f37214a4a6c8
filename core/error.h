// The one error convention: a std::runtime_error whose message starts with what it is about (a file, a config
// key, a dataset path), then ': ' and what is wrong. app/main.cpp prints it as "sfa: error: <message>".
#pragma once
#include <stdexcept>
#include <string>

namespace sfa::core {

[[noreturn]] inline void fail(const std::string& where, const std::string& what) {
  throw std::runtime_error(where + ": " + what);
}

}  // namespace sfa::core
