// arl-expert tty: the rating flow in a terminal (works over ssh). Each query is drawn in text
// (the outcome the model rates and the rollout), then a prompt takes a rating, validated here
// and re-asked on bad input; `s` skips (the query stays in the queue), `c` says "can't judge"
// (never asked again, no observation), `r` redraws, `?` helps, `q` quits; `u` takes back the
// latest rating that stands (undo), `a VALUE` (or `a c`) amends it, `h` lists this session's
// ratings with their versions; `d` asks for a demonstration of the episode shown (`d N`: of
// episode N): a worker re-executes it through arl-policy, and its trajectory is drawn when it
// arrives. Several experts: the query shown is claimed (QueryClaim); queries another expert
// claimed first are shown last, and when one is shown all the same the expert is told who is
// looking at it. Line-based, so that any terminal can have it.
#pragma once

#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "clients/expert/rating_desk.h"

namespace arl {

class TtyExpert {
 public:
  // input_fd: the terminal (read line by line, polled so that the queue stays live).
  TtyExpert(RatingDesk& desk, int input_fd, std::ostream& out);
  // Until `q`, end of input or shutdownRequested(). Returns the process exit code.
  int run();

 private:
  using Key = std::pair<std::string, std::uint64_t>;
  std::optional<PendingQuery> next() const;
  void show(const PendingQuery& p);
  // Claims of other experts on the query shown: moves to a free query if another expert's claim
  // came first and this one has not typed anything yet; otherwise says who is looking at it, and
  // when they no longer are.
  void followClaims();
  void prompt();
  void handle(const std::string& line);
  void rate(double value, bool cant_judge = false);
  void undo();
  void amendLast(const std::string& what);
  void history();
  void demonstrate(const std::string& what);
  // Prints what became of the demonstrations asked for (queued, arrived, refused) since last time.
  void reportDemonstrations();
  // Sends nothing itself: waits for and prints the answer to an amendment or undo just sent.
  void reportCorrection(const Key& key, const std::chrono::steady_clock::time_point& sent);
  // Waits for the ack of the rating just sent; prints it in words.
  std::optional<AckEvent> awaitAck(const Key& key);

  RatingDesk& desk_;
  int fd_;
  std::ostream& out_;
  std::optional<PendingQuery> current_;
  std::chrono::steady_clock::time_point shown_at_;
  std::chrono::steady_clock::time_point claimed_at_;  // the claim on current_ last written
  bool started_ = false;                      // the expert typed something while current_ was shown
  std::optional<std::string> looking_noted_;  // the other expert last said to look at current_
  // When each query was first shown: the expert's time counts from there, across skips.
  std::map<Key, std::chrono::steady_clock::time_point> first_shown_;
  std::map<Key, int> skipped_;
  std::uint64_t acks_seen_ = 0;
  bool waiting_shown_ = false;
  bool quit_ = false;
  std::optional<AckEvent> last_accepted_;
  std::uint64_t demo_seen_ = 0;  // DemoEvent sequence printed so far
  std::map<std::uint64_t, arl::dds::RewardQuery>
      demo_of_;  // request -> the query it was asked from
};

}  // namespace arl
