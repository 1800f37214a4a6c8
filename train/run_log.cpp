#include "train/run_log.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace sfa::train {

namespace {

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

std::string format_value(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::vector<LogRow> RunLog::read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read the run log");
  std::string line;
  if (!std::getline(in, line)) return {};
  const std::vector<std::string> header = split_csv(line);
  if (header.size() < 3 || header[0] != "step" || header[1] != "epoch" || header[2] != "split")
    throw std::runtime_error(path + ": not a run log (header must start with step,epoch,split)");
  std::vector<LogRow> rows;
  int64_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv(line);
    if (cells.size() != header.size())
      throw std::runtime_error(path + ": line " + std::to_string(line_no) + " has " + std::to_string(cells.size()) +
                               " cells, the header " + std::to_string(header.size()));
    LogRow r;
    try {
      r.step = std::stoll(cells[0]);
      r.epoch = std::stoll(cells[1]);
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": line " + std::to_string(line_no) + ": step/epoch are not integers");
    }
    r.split = cells[2];
    for (size_t c = 3; c < cells.size(); ++c)
      if (!cells[c].empty()) r.values[header[c]] = std::strtod(cells[c].c_str(), nullptr);
    rows.push_back(std::move(r));
  }
  return rows;
}

RunLog::RunLog(const std::string& path, std::vector<std::string> columns, int64_t keep_until_step,
               int64_t keep_val_epochs)
    : path_(path), columns_(std::move(columns)) {
  if (keep_until_step >= 0 && std::filesystem::exists(path))
    for (LogRow& r : read(path))
      if ((r.split == "train" && r.step <= keep_until_step) || (r.split == "val" && r.epoch < keep_val_epochs))
        rows_.push_back(std::move(r));
  // Rewritten through a temporary file so a crash here never loses the kept rows.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write the run log");
    out << "step,epoch,split";
    for (const std::string& c : columns_) out << ',' << c;
    out << '\n';
    for (const LogRow& r : rows_) {
      out << r.step << ',' << r.epoch << ',' << r.split;
      for (const std::string& c : columns_) {
        out << ',';
        auto it = r.values.find(c);
        if (it != r.values.end()) out << format_value(it->second);
      }
      out << '\n';
    }
    if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  std::filesystem::rename(tmp, path);
  out_.open(path, std::ios::app);
  if (!out_) throw std::runtime_error(path + ": cannot append to the run log");
}

void RunLog::write(const LogRow& row) {
  out_ << row.step << ',' << row.epoch << ',' << row.split;
  for (const std::string& c : columns_) {
    out_ << ',';
    auto it = row.values.find(c);
    if (it != row.values.end()) out_ << format_value(it->second);
  }
  out_ << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed (disk full?)");
  rows_.push_back(row);
}

}  // namespace sfa::train
