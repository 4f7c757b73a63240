// Submit -> ack latency of a rating at arl-reward, with the store's commit in it (or without a
// store, for comparison). Starts arl-reward on a vanilla via-point config (every episode is a
// query), answers N queries and times each rating from its write to its RatingAck.
// Usage: ack_latency [--no-store] [N]; prints median, p90, max in ms.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench/bench_args.h"
#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"

extern char** environ;

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  bool store = true;
  int n = 200;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--no-store") {
      store = false;
    } else {
      n = static_cast<int>(arl::bench::wholeNumber("ack_latency", "RATINGS", argv[i], 1));
    }
  }
  const int domain = 30 + static_cast<int>(getpid() % 150);
  const std::string dir = "/tmp/arl-ack-latency-" + std::to_string(getpid());
  const std::string bin = ARL_BIN_DIR "/arl-reward";
  std::vector<std::string> args = {bin,
                                   "--domain",
                                   std::to_string(domain),
                                   "--experiment",
                                   "ack",
                                   "--set",
                                   "task { via_point {} } acquisition: VANILLA"};
  if (store) args.insert(args.end(), {"--store", dir});
  std::vector<char*> cargs;
  for (auto& a : args) cargs.push_back(a.data());
  cargs.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, bin.c_str(), nullptr, nullptr, cargs.data(), environ) != 0) return 2;

  arl::dds::Participant p(domain, "ack-latency");
  arl::dds::Writer<arl::dds::RewardRequest> requests(p, arl::topics::kRewardRequest,
                                                     arl::dds::TopicClass::kWork);
  arl::dds::Reader<arl::dds::RewardReply> replies(p, arl::topics::kRewardReply,
                                                  arl::dds::TopicClass::kWork);
  arl::dds::Reader<arl::dds::RewardQuery> queries(p, arl::topics::kRewardQuery,
                                                  arl::dds::TopicClass::kQuery);
  arl::dds::Writer<arl::dds::ExpertRating> ratings(p, arl::topics::kExpertRating,
                                                   arl::dds::TopicClass::kWork);
  arl::dds::Reader<arl::dds::RatingAck> acks(p, arl::topics::kRatingAck,
                                             arl::dds::TopicClass::kWork);
  if (!requests.waitForReaders(1, 20s) || !ratings.waitForReaders(1, 20s) ||
      !acks.waitForWriters(1, 20s)) {
    std::fprintf(stderr, "arl-reward did not come up\n");
    return 2;
  }
  arl::dds::RewardRequest r;
  r.experiment_id("ack");
  r.iteration(0);
  r.request_id(1);
  r.outcome_dim(1);
  r.omega_dim(20);
  r.task_config("via_point {}");
  for (int i = 0; i < n; ++i) {
    r.episode_ids().push_back(static_cast<std::uint64_t>(i));
    r.outcomes().push_back(0.01 * i);
    r.seeds().push_back(static_cast<std::uint64_t>(i));
    r.omegas().insert(r.omegas().end(), 20, 0.0);
    r.trajectories().push_back(arl::dds::DisplayTrajectory());
  }
  requests.write(r);
  std::vector<double> ms;
  std::uint64_t last = 0;
  while (static_cast<int>(ms.size()) < n) {
    queries.wait(100ms);
    for (const auto& s : queries.take()) {
      if (!s.valid() || s.data.query_id() <= last) continue;
      last = s.data.query_id();
      arl::dds::ExpertRating rating;
      rating.experiment_id("ack");
      rating.query_id(s.data.query_id());
      rating.expert_id("bench");
      rating.rating(500.0);
      const auto t0 = Clock::now();
      ratings.write(rating);
      bool got = false;
      while (!got) {
        acks.wait(50ms);
        for (const auto& a : acks.take()) {
          if (a.valid() && a.data.query_id() == rating.query_id()) got = true;
        }
      }
      ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }
  kill(pid, SIGTERM);
  waitpid(pid, nullptr, 0);
  std::filesystem::remove_all(dir);
  std::sort(ms.begin(), ms.end());
  std::printf("%s: %d ratings, submit->ack median %.2f ms, p90 %.2f ms, max %.2f ms\n",
              store ? "with store (commit before ack)" : "without store", n, ms[ms.size() / 2],
              ms[ms.size() * 9 / 10], ms.back());
  arl::dds::exitProcess(0);
}
