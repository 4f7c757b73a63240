// Amend / undo against a real arl-reward process on an experiment store, over real DDS: this
// test is the policy service and two experts. An amendment names the rating version it replaces;
// the reward service acknowledges it (RATING_AMENDED), stores it as a new rating event linked to
// the one it replaces (both kept), and uses it from the next iteration on: the next RewardReply's
// mean at that outcome moves toward the amended value. A copy of the same amendment is kept once;
// a second amendment of the same version, another expert's amendment, an amendment of a query
// never rated and an out-of-range one are refused with their verdicts. After kill -9 and a
// restart the replay reaches the same model (the same reply, bit for bit) and the versions go on;
// an undo withdraws the observation and gives the budget back, so the learner asks again.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "services/common/dds/participant.h"
#include "services/common/dds/topics.h"
#include "services/store/experiment_store.h"

extern char** environ;

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Fixed hyperparameters (prior 0 +- 500, noise 10): the model's response to a rating is exact
// arithmetic, not a fit. Two warm-start queries in iteration 0, a budget of two in all.
const char* const kConfig =
    "task { via_point {} } query { initial_ratings: 2 budget: 2 scale_min: 0 scale_max: 1000 } "
    "reward_model { fit_hyperparameters: false signal_std: 500 length_scale: 0.1 noise_std: 10 }";

class RewardProcess {
 public:
  RewardProcess(int domain, const std::string& store, const std::string& log) {
    const std::string bin = ARL_BIN_DIR "/arl-reward";
    std::vector<std::string> args = {bin,
                                     "--domain",
                                     std::to_string(domain),
                                     "--experiment",
                                     "amend-test",
                                     "--set",
                                     kConfig,
                                     "--store",
                                     store};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    EXPECT_EQ(posix_spawn(&pid_, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~RewardProcess() { stop(SIGTERM); }
  void stop(int signal) {
    if (pid_ <= 0) return;
    kill(pid_, signal);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
};

template <class T>
std::vector<T> takeValid(dds::Reader<T>& r, std::chrono::milliseconds timeout,
                         std::size_t at_least = 1) {
  std::vector<T> out;
  const auto deadline = Clock::now() + timeout;
  while (out.size() < at_least && Clock::now() < deadline) {
    r.wait(20ms);
    for (auto& s : r.take()) {
      if (s.valid()) out.push_back(s.data);
    }
  }
  return out;
}

// Every iteration's request carries the same three episodes (ids 0, 1, 2): the reply's mean at
// each is the model's prediction there after that iteration.
arl::dds::RewardRequest request(std::uint32_t iteration, std::uint64_t request_id) {
  arl::dds::RewardRequest r;
  r.experiment_id("amend-test");
  r.iteration(iteration);
  r.request_id(request_id);
  r.outcome_dim(1);
  r.omega_dim(2);
  r.task_config("via_point {}");
  const double distances[] = {0.5, 0.4, 0.3};
  for (std::uint64_t i = 0; i < 3; ++i) {
    r.episode_ids().push_back(i);
    r.outcomes().push_back(distances[i]);
    r.seeds().push_back(7 + i);
    r.omegas().insert(r.omegas().end(), 2, 0.0);
    r.trajectories().push_back(arl::dds::DisplayTrajectory());
  }
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

class RewardAmendTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 20 + static_cast<int>((getpid() + 91) % 200);
    dir_ =
        std::filesystem::temp_directory_path() / ("arl-reward-amend-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string store() const { return (dir_ / "store").string(); }
  std::string log() const { return (dir_ / "reward.log").string(); }

  int domain_ = 0;
  std::filesystem::path dir_;
};

TEST_F(RewardAmendTest, AmendReplacesTheObservationKeepsBothAndSurvivesARestart) {
  dds::Participant p(domain_, "reward-amend-test");
  dds::Writer<arl::dds::RewardRequest> requests(p, topics::kRewardRequest, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardReply> replies(p, topics::kRewardReply, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardQuery> queries(p, topics::kRewardQuery, dds::TopicClass::kQuery);
  dds::Writer<arl::dds::ExpertRating> ratings(p, topics::kExpertRating, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RatingAck> acks(p, topics::kRatingAck, dds::TopicClass::kWork);
  // Sends a rating (amends_version 0) or a correction; returns its ack.
  auto send = [&](const std::string& expert, std::uint64_t query_id, double value,
                  std::uint32_t amends = 0, bool withdraw = false) {
    arl::dds::ExpertRating r;
    r.experiment_id("amend-test");
    r.query_id(query_id);
    r.expert_id(expert);
    r.rating(value);
    r.client_kind("test");
    r.amends_version(amends);
    r.withdraw(withdraw);
    EXPECT_TRUE(ratings.write(r));
    const auto a = takeValid(acks, 10s);
    EXPECT_EQ(a.size(), 1u);
    return a.empty() ? arl::dds::RatingAck() : a.front();
  };
  auto nextQuery = [&](const std::set<std::uint64_t>& known) {
    const auto deadline = Clock::now() + 20s;
    while (Clock::now() < deadline) {
      for (const auto& q : takeValid(queries, 100ms)) {
        if (!known.count(q.query_id())) return q;
      }
    }
    ADD_FAILURE() << "no new query";
    return arl::dds::RewardQuery();
  };
  auto replyOf = [&](std::uint32_t iteration) {
    const auto deadline = Clock::now() + 20s;
    while (Clock::now() < deadline) {
      for (const auto& r : takeValid(replies, 100ms)) {
        if (r.iteration() == iteration) return r;
      }
    }
    ADD_FAILURE() << "no reply for iteration " << iteration;
    return arl::dds::RewardReply();
  };
  const std::string file = store::storeFile(store());
  auto storedRatings = [&] {
    store::StoreOptions existing;
    existing.existing = true;
    return store::ExperimentStore(file, existing).ratings();
  };

  auto reward = std::make_unique<RewardProcess>(domain_, store(), log());
  ASSERT_TRUE(requests.waitForReaders(1, 20s));
  ASSERT_TRUE(ratings.waitForReaders(1, 20s));
  ASSERT_TRUE(acks.waitForWriters(1, 20s));

  // Iteration 0: two warm-start queries, rated 900 (alice) and 100 (alice).
  ASSERT_TRUE(requests.write(request(0, 1)));
  const arl::dds::RewardQuery qa = nextQuery({});
  const arl::dds::RatingAck first = send("alice", qa.query_id(), 900.0);
  EXPECT_EQ(first.verdict(), arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(first.version(), 1u);
  // Before it is rated, the second query has nothing to amend.
  const arl::dds::RewardQuery qb = nextQuery({qa.query_id()});
  EXPECT_EQ(send("alice", qb.query_id(), 300.0, 1).verdict(), arl::dds::RATING_NOTHING_TO_AMEND);
  EXPECT_EQ(send("alice", qb.query_id(), 100.0).verdict(), arl::dds::RATING_ACCEPTED);
  const arl::dds::RewardReply r0 = replyOf(0);
  ASSERT_EQ(r0.mean().size(), 3u);
  const std::size_t a = qa.episode_id();
  ASSERT_LT(a, 3u);
  EXPECT_GT(r0.mean()[a], 800.0);  // 900 with noise 10 under a prior of 500

  // The refusals, each with its verdict and a reason in words.
  const arl::dds::RatingAck unknown = send("alice", 424242, 500.0, 1);
  EXPECT_EQ(unknown.verdict(), arl::dds::RATING_NOTHING_TO_AMEND);
  EXPECT_NE(unknown.reason().find("no stored rating"), std::string::npos) << unknown.reason();
  const arl::dds::RatingAck other = send("bob", qa.query_id(), 500.0, 1);
  EXPECT_EQ(other.verdict(), arl::dds::RATING_NOT_YOURS);
  EXPECT_EQ(other.rated_by(), "alice");
  EXPECT_NE(other.reason().find("only that expert may amend it"), std::string::npos);
  EXPECT_EQ(send("alice", qa.query_id(), 5000.0, 1).verdict(), arl::dds::RATING_OUT_OF_RANGE);
  EXPECT_EQ(send("alice", qa.query_id(), 500.0, 7).verdict(), arl::dds::RATING_STALE_VERSION);
  EXPECT_EQ(storedRatings().size(), 2u);  // nothing refused was stored

  // The amendment: version 1 (900) -> version 2 (200).
  const arl::dds::RatingAck amended = send("alice", qa.query_id(), 200.0, 1);
  EXPECT_EQ(amended.verdict(), arl::dds::RATING_AMENDED) << amended.reason();
  EXPECT_EQ(amended.version(), 2u);
  EXPECT_EQ(amended.amends_version(), 1u);
  EXPECT_NE(amended.reason().find("from iteration 1"), std::string::npos) << amended.reason();
  // Its copy (an ack lost) is acknowledged and kept once; another amendment of version 1 is not.
  EXPECT_EQ(send("alice", qa.query_id(), 200.0, 1).verdict(), arl::dds::RATING_AMENDED);
  const arl::dds::RatingAck twice = send("alice", qa.query_id(), 250.0, 1);
  EXPECT_EQ(twice.verdict(), arl::dds::RATING_STALE_VERSION);
  EXPECT_EQ(twice.version(), 2u);
  EXPECT_NE(twice.reason().find("already amended"), std::string::npos) << twice.reason();

  // The record keeps both, the amendment naming the rating it replaces.
  std::vector<store::StoredRating> kept = storedRatings();
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].kind, "rating");
  EXPECT_EQ(kept[0].rating, 900.0);
  EXPECT_EQ(kept[2].kind, store::kAmendmentKind);
  EXPECT_EQ(kept[2].query_id, qa.query_id());
  EXPECT_EQ(kept[2].rating, 200.0);
  EXPECT_EQ(kept[2].amends_rating_id, kept[0].rating_id);
  EXPECT_EQ(kept[2].applies_from_iteration, 1u);
  EXPECT_EQ(kept[2].expert_id, "alice");

  // Iteration 1: the model now has 200 at that outcome (the budget is spent: nothing is asked).
  ASSERT_TRUE(requests.write(request(1, 2)));
  const arl::dds::RewardReply r1 = replyOf(1);
  ASSERT_EQ(r1.mean().size(), 3u);
  EXPECT_EQ(r1.queries(), 0u);
  EXPECT_LT(std::abs(r1.mean()[a] - 200.0), 30.0) << r1.mean()[a];
  EXPECT_LT(std::abs(r1.mean()[a] - 200.0), std::abs(r0.mean()[a] - 200.0));

  // kill -9 and a restart: the replay applies the amendment at the same point.
  reward->stop(SIGKILL);
  reward = std::make_unique<RewardProcess>(domain_, store(), log());
  // The dead process's endpoints may still count as matched: re-send (as arl-policy does)
  // until the new one answers.
  arl::dds::RewardReply r2;
  for (int attempt = 0; attempt < 20 && r2.mean().empty(); ++attempt) {
    ASSERT_TRUE(requests.write(request(2, 3)));
    for (const auto& r : takeValid(replies, 1s)) {
      if (r.iteration() == 2) r2 = r;
    }
  }
  ASSERT_EQ(r2.mean().size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r2.mean()[i], r1.mean()[i]) << i;
  EXPECT_EQ(slurp(log()).find("gives another reply"), std::string::npos) << slurp(log());
  // The versions survive too: version 1 is stale, version 2 can be undone.
  EXPECT_EQ(send("alice", qa.query_id(), 300.0, 1).verdict(), arl::dds::RATING_STALE_VERSION);
  const arl::dds::RatingAck undone = send("alice", qa.query_id(), 0.0, 2, true);
  EXPECT_EQ(undone.verdict(), arl::dds::RATING_WITHDRAWN) << undone.reason();
  EXPECT_EQ(undone.version(), 3u);
  const arl::dds::RatingAck after = send("alice", qa.query_id(), 400.0, 3);
  EXPECT_EQ(after.verdict(), arl::dds::RATING_STALE_VERSION);
  EXPECT_NE(after.reason().find("taken back"), std::string::npos) << after.reason();
  kept = storedRatings();
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept[3].kind, store::kUndoKind);
  EXPECT_EQ(kept[3].amends_rating_id, kept[2].rating_id);
  EXPECT_EQ(kept[3].applies_from_iteration, 3u);

  // Iteration 3: the observation is withdrawn and its query given back to the budget, so the
  // learner asks again (a new query id); the episode left unrated is asked about.
  ASSERT_TRUE(requests.write(request(3, 4)));
  const arl::dds::RewardQuery again = nextQuery({qa.query_id(), qb.query_id()});
  EXPECT_GT(again.query_id(), qb.query_id());
  EXPECT_NE(again.episode_id(), qb.episode_id());
  EXPECT_EQ(send("alice", again.query_id(), 600.0).verdict(), arl::dds::RATING_ACCEPTED);
  const arl::dds::RewardReply r3 = replyOf(3);
  ASSERT_EQ(r3.mean().size(), 3u);
  EXPECT_EQ(r3.queries(), 1u);
  EXPECT_EQ(r3.ratings(), 3u);  // questions asked: the withdrawn one was asked too
  if (again.episode_id() == qa.episode_id()) {
    EXPECT_LT(std::abs(r3.mean()[a] - 600.0), 30.0) << r3.mean()[a];
  } else {
    EXPECT_LT(std::abs(r3.mean()[a]), std::abs(r1.mean()[a]));  // back toward the prior
  }
}

}  // namespace
}  // namespace arl
