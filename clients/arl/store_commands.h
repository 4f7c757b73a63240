// `arl export DIR --ratings out.jsonl`: every rating of an experiment store, one JSON object per
// line ({"outcome": [..], "rating": r, "episode_id", "query_id", "expert_id", "iteration",
// "unix_time_ns", ...}), the format `reward_model { prior_ratings: ... }` reads.
// `arl replay DIR`: recomputes a finished experiment in-process from its store (the stored
// outcomes and ratings stand in for the workers and the expert) and checks the result against
// the recorded summary.json.
#pragma once

#include <string>

namespace arl {

// DIR: an output directory (its store in DIR/store), a store directory, or the store file.
std::string findStoreFile(const std::string& dir);
int runExportCommand(const std::string& dir, const std::string& ratings_out);
int runReplayCommand(const std::string& dir);

}  // namespace arl
