// The CSV log of a run (`runs/<name>/log.csv`, train/README.md "Run folder"): one row per training step
// (split = train: the step's losses, lr, samples/s) and one per validation (split = val: the epoch's mean losses and
// metrics), columns fixed by the task. Every row is flushed as it is written. On --resume the rows after the
// checkpoint are dropped first, so the log reads as if the run had never stopped.
#pragma once
#include <cstdint>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace sfa::train {

struct LogRow {
  int64_t step = 0;   // optimizer steps done
  int64_t epoch = 0;  // 0-based
  std::string split;  // "train" | "val"
  std::map<std::string, double> values;
};

class RunLog {
 public:
  // Opens `path`; with `keep_until_step` >= 0 the existing rows are kept up to that step (train rows with step <=
  // it, val rows of epochs < keep_val_epochs), otherwise the file is started afresh.
  RunLog(const std::string& path, std::vector<std::string> columns, int64_t keep_until_step = -1,
         int64_t keep_val_epochs = 0);
  void write(const LogRow& row);
  const std::vector<LogRow>& rows() const { return rows_; }  // everything logged, kept rows included
  const std::vector<std::string>& columns() const { return columns_; }

  // Reads a log written by RunLog (for plots and tests); throws naming the file on a malformed one.
  static std::vector<LogRow> read(const std::string& path);

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<LogRow> rows_;
  std::ofstream out_;
};

}  // namespace sfa::train
