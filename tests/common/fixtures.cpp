#include "tests/common/fixtures.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sfa::testing {

Fixtures::Fixtures(const std::string& path) : path_(path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open fixture file (run the script in tests/fixtures/?)");
  std::string word;
  while (in >> word) {
    if (word[0] == '#') {
      std::string rest;
      std::getline(in, rest);
      continue;
    }
    if (word != "tensor") throw std::runtime_error(path + ": expected 'tensor', got '" + word + "'");
    FixtureTensor t;
    std::string name;
    int ndim = -1;
    if (!(in >> name >> ndim) || ndim < 0 || ndim > 8)
      throw std::runtime_error(path + ": bad tensor header for '" + name + "'");
    int64_t numel = 1;
    for (int d = 0; d < ndim; ++d) {
      int64_t s;
      if (!(in >> s) || s < 0) throw std::runtime_error(path + ": bad shape of '" + name + "'");
      t.shape.push_back(s);
      numel *= s;
    }
    t.values.resize(numel);
    for (int64_t i = 0; i < numel; ++i)
      if (!(in >> t.values[i]))
        throw std::runtime_error(path + ": tensor '" + name + "' has fewer than " + std::to_string(numel) + " values");
    tensors_[name] = std::move(t);
  }
}

const FixtureTensor& Fixtures::get(const std::string& name) const {
  auto it = tensors_.find(name);
  if (it == tensors_.end()) throw std::runtime_error(path_ + ": no tensor named '" + name + "'");
  return it->second;
}

std::vector<std::string> Fixtures::names_with_prefix(const std::string& prefix) const {
  std::vector<std::string> out;
  for (auto& [k, v] : tensors_)
    if (k.compare(0, prefix.size(), prefix) == 0) out.push_back(k);
  return out;
}

std::string test_data(const std::string& name) { return std::string(SFA_TEST_DATA) + "/" + name; }

}  // namespace sfa::testing
