// arl-reward on an experiment store, over real DDS: this test is the policy service and the
// expert. A rating is acknowledged ACCEPTED only once committed (a locked store gets it refused,
// NOT_STORED, and nothing stored); after kill -9 and a restart on the store the pending query
// comes back under its own id, its rating is accepted, rated queries are not asked again and new
// ids never re-use old ones; oversized expert ids, a flood of bad ratings, non-finite outcomes
// and unusable stores are refused with a reason.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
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

const char* const kConfig =
    "task { via_point {} } query { initial_ratings: 2 scale_min: -1000 scale_max: 2000 }";

// arl-reward as a child process, its output in a file.
class RewardProcess {
 public:
  RewardProcess(int domain, const std::string& store, const std::string& log,
                std::vector<std::string> extra = {})
      : log_(log) {
    const std::string bin = ARL_BIN_DIR "/arl-reward";
    std::vector<std::string> args = {bin,
                                     "--domain",
                                     std::to_string(domain),
                                     "--experiment",
                                     "store-test",
                                     "--set",
                                     kConfig,
                                     "--store",
                                     store};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    EXPECT_EQ(posix_spawn(&pid_, bin.c_str(), &actions, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&actions);
  }
  // A service that does not stop when asked is a failure of its own, said with its log, not a
  // test that hangs until ctest's time-out.
  ~RewardProcess() {
    if (pid_ <= 0) return;
    kill(pid_, SIGTERM);
    if (waitExit(std::chrono::seconds(30)) == -1) {
      std::ifstream f(log_);
      std::stringstream out;
      out << f.rdbuf();
      ADD_FAILURE() << "arl-reward did not exit within 30 s of SIGTERM; its log:\n" << out.str();
      stop(SIGKILL);
    }
  }
  void stop(int signal) {
    if (pid_ <= 0) return;
    kill(pid_, signal);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  // The exit code if it exits within `timeout`, else -1.
  int waitExit(std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }

 private:
  std::string log_;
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

arl::dds::RewardRequest request(std::uint32_t iteration, std::uint64_t request_id,
                                const std::vector<double>& distances) {
  arl::dds::RewardRequest r;
  r.experiment_id("store-test");
  r.iteration(iteration);
  r.request_id(request_id);
  r.outcome_dim(1);
  r.omega_dim(20);
  r.task_config("via_point {}");
  for (std::size_t i = 0; i < distances.size(); ++i) {
    r.episode_ids().push_back(100 * iteration + i);
    r.outcomes().push_back(distances[i]);
    r.seeds().push_back(7 + i);
    r.omegas().insert(r.omegas().end(), 20, 0.0);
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

class RewardStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = 20 + static_cast<int>((getpid() + 37) % 200);
    dir_ =
        std::filesystem::temp_directory_path() / ("arl-reward-store-" + std::to_string(getpid()));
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

TEST_F(RewardStoreTest, AcksAfterCommitAndResumesThePendingQueryAfterKill9) {
  dds::Participant p(domain_, "reward-store-test");
  dds::Writer<arl::dds::RewardRequest> requests(p, topics::kRewardRequest, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardReply> replies(p, topics::kRewardReply, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardQuery> queries(p, topics::kRewardQuery, dds::TopicClass::kQuery);
  dds::Writer<arl::dds::ExpertRating> ratings(p, topics::kExpertRating, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RatingAck> acks(p, topics::kRatingAck, dds::TopicClass::kWork);
  auto rateAs = [&](const std::string& expert, std::uint64_t query_id, double value) {
    arl::dds::ExpertRating r;
    r.experiment_id("store-test");
    r.query_id(query_id);
    r.expert_id(expert);
    r.rating(value);
    EXPECT_TRUE(ratings.write(r));
    const auto a = takeValid(acks, 10s);
    EXPECT_EQ(a.size(), 1u);
    return a.empty() ? arl::dds::RatingAck() : a.front();
  };
  auto rate = [&](std::uint64_t query_id, double value) { return rateAs("test", query_id, value); };
  auto nextQuery = [&](const std::set<std::uint64_t>& known) {
    const auto deadline = Clock::now() + 20s;
    while (Clock::now() < deadline) {
      for (const auto& q : takeValid(queries, 100ms)) {
        if (!q.closed() && !known.count(q.query_id())) return q;
      }
    }
    ADD_FAILURE() << "no new query";
    return arl::dds::RewardQuery();
  };
  const std::string file = store::storeFile(store());
  auto storedRatings = [&] {
    store::StoreOptions existing;
    existing.existing = true;
    return store::ExperimentStore(file, existing).ratings();
  };

  auto reward = std::make_unique<RewardProcess>(domain_, store(), log(),
                                                std::vector<std::string>{"--store-busy-ms", "200"});
  ASSERT_TRUE(requests.waitForReaders(1, 20s));
  ASSERT_TRUE(ratings.waitForReaders(1, 20s));
  ASSERT_TRUE(acks.waitForWriters(1, 20s));
  ASSERT_TRUE(requests.write(request(0, 1, {0.5, 0.4, 0.3})));
  const arl::dds::RewardQuery q1 = nextQuery({});

  {  // Another process holds the store's write lock: the rating is refused, not acknowledged.
    store::Database other(file, false, 1000);
    other.exec("BEGIN EXCLUSIVE");
    const arl::dds::RatingAck refused = rate(q1.query_id(), 950.0);
    EXPECT_EQ(refused.verdict(), arl::dds::RATING_NOT_STORED);
    EXPECT_NE(refused.reason().find("locked"), std::string::npos) << refused.reason();
    other.exec("ROLLBACK");
  }
  EXPECT_TRUE(storedRatings().empty());
  EXPECT_EQ(rate(q1.query_id(), 950.0).verdict(), arl::dds::RATING_ACCEPTED);
  std::vector<store::StoredRating> kept = storedRatings();  // committed before the ack
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].query_id, q1.query_id());
  EXPECT_EQ(kept[0].rating, 950.0);
  EXPECT_EQ(kept[0].expert_id, "test");
  // The same rating again (its ack lost): acknowledged, stored once.
  EXPECT_EQ(rate(q1.query_id(), 950.0).verdict(), arl::dds::RATING_ACCEPTED);
  EXPECT_EQ(storedRatings().size(), 1u);

  // A 200 000-character expert id is refused and not echoed back.
  const arl::dds::RatingAck huge = rateAs(std::string(200000, 'x'), q1.query_id(), 1.0);
  EXPECT_EQ(huge.verdict(), arl::dds::RATING_INVALID);
  EXPECT_TRUE(huge.expert_id().empty());
  EXPECT_NE(huge.reason().find("200000"), std::string::npos) << huge.reason();

  // The second warm-start query is pending: kill -9, restart on the store.
  const arl::dds::RewardQuery q2 = nextQuery({q1.query_id()});
  EXPECT_GT(q2.query_id(), q1.query_id());
  reward->stop(SIGKILL);
  reward = std::make_unique<RewardProcess>(domain_, store(), log());
  // The restarted service re-opens the pending query under its id (and does not ask q1 again).
  const arl::dds::RewardQuery again = nextQuery({});
  EXPECT_EQ(again.query_id(), q2.query_id());
  EXPECT_EQ(again.episode_id(), q2.episode_id());
  ASSERT_TRUE(acks.waitForWriters(1, 20s));
  EXPECT_EQ(rate(q2.query_id(), 970.0).verdict(), arl::dds::RATING_ACCEPTED);
  // Further queries get new ids; answer them until the reply of iteration 0 comes.
  std::set<std::uint64_t> seen = {q1.query_id(), q2.query_id()};
  std::vector<arl::dds::RewardReply> reply;
  const auto deadline = Clock::now() + 30s;
  ASSERT_TRUE(requests.write(request(0, 2, {0.5, 0.4, 0.3})));  // the policy's re-send
  while (reply.empty() && Clock::now() < deadline) {
    for (const auto& q : takeValid(queries, 100ms)) {
      if (!q.closed() && seen.insert(q.query_id()).second) {
        EXPECT_GT(q.query_id(), q2.query_id());
        rate(q.query_id(), 940.0);
      }
    }
    reply = takeValid(replies, 100ms);
  }
  ASSERT_FALSE(reply.empty());
  EXPECT_EQ(reply.front().iteration(), 0u);
  EXPECT_EQ(reply.front().ratings(), seen.size());
  kept = storedRatings();
  ASSERT_EQ(kept.size(), seen.size());
  EXPECT_EQ(kept[0].rating, 950.0);
  EXPECT_EQ(kept[1].query_id, q2.query_id());
  EXPECT_EQ(kept[1].rating, 970.0);

  // A flood of 20 000 bad ratings from one sender: a bounded number is acknowledged.
  arl::dds::ExpertRating bad;
  bad.experiment_id("store-test");
  bad.query_id(q1.query_id());
  bad.expert_id("flood");
  bad.rating(1.0);
  const auto flood_start = Clock::now();
  int written = 0;
  // Each for another unknown query id: one instance each (a work topic keeps 4 samples per
  // instance, which throttles repeats of one id by itself).
  while (written < 20000) {
    bad.query_id(1000000 + static_cast<std::uint64_t>(written));
    if (!ratings.write(bad)) break;
    ++written;
  }
  const auto flood_acks = takeValid(acks, 3s, 20000);
  const double seconds = std::chrono::duration<double>(Clock::now() - flood_start).count();
  EXPECT_GE(written, 2000);
  EXPECT_GE(flood_acks.size(), 50u);
  // The budget: a burst of 100, then 50 per second.
  EXPECT_LE(static_cast<double>(flood_acks.size()), 100 + 50 * seconds + 10)
      << written << " written in " << seconds << " s";
  for (const auto& a : flood_acks) EXPECT_EQ(a.verdict(), arl::dds::RATING_UNKNOWN_QUERY);
  EXPECT_EQ(storedRatings().size(), seen.size());

  // A request with a non-finite outcome is answered with an error naming it.
  arl::dds::RewardRequest nan = request(1, 3, {0.5, std::nan("")});
  ASSERT_TRUE(requests.write(nan));
  std::vector<arl::dds::RewardReply> error;
  const auto until = Clock::now() + 10s;
  while (error.empty() && Clock::now() < until) {
    for (const auto& r : takeValid(replies, 100ms)) {
      if (r.iteration() == 1) error.push_back(r);
    }
  }
  ASSERT_EQ(error.size(), 1u);
  EXPECT_NE(error.front().error().find("non-finite"), std::string::npos) << error.front().error();
  EXPECT_NE(slurp(log()).find("dropped unacknowledged"), std::string::npos) << slurp(log());
}

TEST_F(RewardStoreTest, RefusesUnusableStoresSayingWhy) {
  const std::string file = store::storeFile(store());
  std::filesystem::create_directories(store());
  auto refused = [&](const std::string& what) {
    std::filesystem::remove(log());
    RewardProcess reward(domain_, store(), log());
    EXPECT_EQ(reward.waitExit(20s), 2) << what;
    const std::string out = slurp(log());
    EXPECT_NE(out.find(what), std::string::npos) << out;
  };
  {  // from a newer ARL
    store::ExperimentStore s(file);
    store::Database db(file, false, 1000);
    db.exec("INSERT INTO schema_version VALUES (99, 0)");
  }
  refused("newer");
  std::filesystem::remove_all(store());
  std::filesystem::create_directories(store());
  {  // another experiment's
    store::ExperimentStore s(file);
    s.openExperiment("other-experiment", "seed: 1");
  }
  refused("holds experiment 'other-experiment'");
  std::filesystem::remove_all(store());
  std::filesystem::create_directories(store());
  std::ofstream(file) << std::string(10000, 'z');  // not a database
  refused("corrupt");
}

// An expert that outlives experiments (the programmed expert of a worker pool) reads one ack
// per rating. Each is an instance in its reader; Fast DDS 2.9.1 keeps an instance whose writer
// left without unregistering it for the reader's life (the soak: 7.6 instances a run). So
// arl-reward unregisters each ack once delivered, and the last ones before it exits.
TEST_F(RewardStoreTest, AnExpertKeepsNoInstanceOfTheAcksItRead) {
  dds::Participant p(domain_, "reward-acks-test");
  dds::Writer<arl::dds::RewardRequest> requests(p, topics::kRewardRequest, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RewardQuery> queries(p, topics::kRewardQuery, dds::TopicClass::kQuery);
  dds::Writer<arl::dds::ExpertRating> ratings(p, topics::kExpertRating, dds::TopicClass::kWork);
  dds::Reader<arl::dds::RatingAck> acks(p, topics::kRatingAck, dds::TopicClass::kWork);
  auto reward = std::make_unique<RewardProcess>(domain_, store(), log());
  ASSERT_TRUE(requests.waitForReaders(1, 20s));
  ASSERT_TRUE(ratings.waitForReaders(1, 20s));
  ASSERT_TRUE(acks.waitForWriters(1, 20s));
  ASSERT_TRUE(requests.write(request(0, 1, {0.5, 0.4, 0.3})));
  const auto known = [&](std::uint64_t query_id) {
    arl::dds::RatingAck key;
    key.experiment_id("store-test");
    key.query_id(query_id);
    return acks.raw()->lookup_instance(&key) != eprosima::fastdds::dds::HANDLE_NIL;
  };
  // Takes acks (noting the accepted ones) until `until` holds or `within` has passed.
  std::set<std::uint64_t> accepted;
  const auto drain = [&](const std::function<bool()>& until, std::chrono::seconds within) {
    for (const auto deadline = Clock::now() + within; !until() && Clock::now() < deadline;) {
      acks.wait(20ms);
      for (const auto& a : acks.take()) {
        if (a.valid() && a.data.verdict() == arl::dds::RATING_ACCEPTED) {
          accepted.insert(a.data.query_id());
        }
      }
    }
    return until();
  };
  std::set<std::uint64_t> asked;
  const auto rateNext = [&] {
    for (const auto deadline = Clock::now() + 20s; Clock::now() < deadline;) {
      for (const auto& q : takeValid(queries, 100ms)) {
        if (q.closed() || !asked.insert(q.query_id()).second) continue;
        arl::dds::ExpertRating r;
        r.experiment_id("store-test");
        r.query_id(q.query_id());
        r.expert_id("test");
        r.rating(900.0);
        EXPECT_TRUE(ratings.write(r));
        return q.query_id();
      }
    }
    ADD_FAILURE() << "no new query";
    return std::uint64_t{0};
  };
  const std::uint64_t first = rateNext();
  EXPECT_TRUE(drain([&] { return accepted.count(first) > 0; }, 10s));
  // Delivered: unregistered, and once taken, gone from this reader.
  EXPECT_TRUE(drain([&] { return !known(first); }, 10s)) << "the ack of query " << first;
  // And once arl-reward has stopped, nothing of its acks is left here (the last ones it
  // unregisters before it exits, whether or not the loop already had).
  const std::uint64_t second = rateNext();
  EXPECT_TRUE(drain([&] { return accepted.count(second) > 0; }, 10s));
  reward.reset();  // SIGTERM, waits for the exit
  EXPECT_TRUE(drain([&] { return !known(second); }, 5s)) << "the ack of query " << second;
}

}  // namespace
}  // namespace arl
