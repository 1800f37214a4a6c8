// The per-object result file of `sfa eval` (docs/eval.md "Files"): one JSON file per object and method holding
// its EpisodeScore, written atomically so an interrupted run resumes from the files that exist.
#pragma once
#include <filesystem>
#include <string>

#include "infer/metrics.h"

namespace sfa::infer {

inline constexpr int kScoreJsonVersion = 2;  // 2: the action diagnosis fields

std::string score_to_json(const EpisodeScore& score);
// Throws std::runtime_error "<file>: <what is wrong>" on malformed JSON, a wrong version or a missing field.
EpisodeScore score_from_json(const std::string& text, const std::string& file_for_errors);

// Temp file + rename; throws std::runtime_error naming the file.
void write_score_json(const std::filesystem::path& file, const EpisodeScore& score);
EpisodeScore read_score_json(const std::filesystem::path& file);

}  // namespace sfa::infer
