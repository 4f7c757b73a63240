// Deterministic per-episode seeding: every random draw of an episode (its omega, the expert's
// noise for its rating) comes from a generator seeded by (experiment seed, stream, episode id),
// so the results do not depend on which process or worker handled the episode, or when.
#pragma once

#include <cstdint>

namespace arl {

// SplitMix64 finaliser: a bijective mix with good avalanche.
constexpr std::uint64_t mixSeed(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

enum class SeedStream : std::uint64_t {
  kPolicySample = 1,  // omega ~ pi
  kExecution = 2,     // the task's own noise
  kExpert = 3,        // the programmed expert's rating noise
  kModel = 4,         // hyperparameter restarts, GP-Hedge
  kInitialPolicy = 5,
  kContext = 6,  // s ~ mu(s), the episode's context (a contextual task's basket, say)
};

constexpr std::uint64_t episodeSeed(std::uint64_t experiment_seed, SeedStream stream,
                                    std::uint64_t episode_id) {
  return mixSeed(mixSeed(mixSeed(experiment_seed) ^ static_cast<std::uint64_t>(stream)) ^
                 episode_id);
}

}  // namespace arl
