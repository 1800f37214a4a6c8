// Golden fixtures written by tests/fixtures/*.py (PyTorch) and read by the C++ tests, no Python at test time.
//
// File format (text, one record per tensor; '#' lines are comments):
//   tensor <name> <ndim> <d0> ... <d_{ndim-1}>
//   <numel values, whitespace separated, row-major, printed with 9 significant digits (%.9g)>
// A scalar has ndim 0 and one value. Integer tensors (indices) are written the same way.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace sfa::testing {

struct FixtureTensor {
  std::vector<int64_t> shape;
  std::vector<double> values;
};

class Fixtures {
 public:
  explicit Fixtures(const std::string& path);  // throws std::runtime_error naming the file on any format error
  const FixtureTensor& get(const std::string& name) const;  // throws when absent
  bool has(const std::string& name) const { return tensors_.count(name) != 0; }
  std::vector<std::string> names_with_prefix(const std::string& prefix) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::map<std::string, FixtureTensor> tensors_;
};

// Path of a file under tests/data.
std::string test_data(const std::string& name);

}  // namespace sfa::testing
