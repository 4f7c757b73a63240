#include "clients/expert/tty/tty_expert.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "clients/expert/tty/terminal_drawing.h"
#include "services/common/shutdown.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// The whole line as one finite number, or nothing ("12abc", "", "nan" are not ratings).
std::optional<double> parseNumber(const std::string& s) {
  if (s.empty() || s.size() > 32) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::string number(double v) {
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

}  // namespace

TtyExpert::TtyExpert(RatingDesk& desk, int input_fd, std::ostream& out)
    : desk_(desk), fd_(input_fd), out_(out) {}

std::optional<PendingQuery> TtyExpert::next() const {
  std::vector<PendingQuery> all = desk_.pending();
  if (all.empty()) return std::nullopt;
  // Queries another expert is looking at go last (their claim came first), then by skips.
  const auto rank = [&](const PendingQuery& p) {
    const auto s = skipped_.find({p.query.experiment_id(), p.query.query_id()});
    const bool claimed =
        desk_.claimedByOther(p.query.experiment_id(), p.query.query_id()).has_value();
    return std::make_pair(claimed ? 1 : 0, s == skipped_.end() ? 0 : s->second);
  };
  std::stable_sort(all.begin(), all.end(),
                   [&](const PendingQuery& a, const PendingQuery& b) { return rank(a) < rank(b); });
  return all.front();
}

void TtyExpert::show(const PendingQuery& p) {
  const arl::dds::RewardQuery& q = p.query;
  const Key key{q.experiment_id(), q.query_id()};
  if (!current_ || Key{current_->query.experiment_id(), current_->query.query_id()} != key) {
    started_ = false;
  }
  current_ = p;
  desk_.claim(q.experiment_id(), q.query_id());
  claimed_at_ = Clock::now();
  shown_at_ =
      first_shown_.emplace(Key{q.experiment_id(), q.query_id()}, Clock::now()).first->second;
  waiting_shown_ = false;
  const std::size_t queued = desk_.pending().size();
  out_ << "\n== Query " << q.query_id() << " - episode " << q.episode_id() << ", iteration "
       << q.iteration() << " - experiment " << q.experiment_id() << " (" << queued
       << " in the queue) ==\n"
       << drawRollout(q) << "  Outcome the model rates:\n"
       << drawOutcome(q);
  // Shown although another expert claimed it first: no free query is waiting.
  looking_noted_ = desk_.claimedByOther(q.experiment_id(), q.query_id());
  if (looking_noted_) {
    out_ << "  " << *looking_noted_ << " is looking at query " << q.query_id()
         << " too (claimed first).\n";
  }
  prompt();
}

void TtyExpert::followClaims() {
  if (!current_) return;
  const arl::dds::RewardQuery& q = current_->query;
  const std::optional<std::string> by = desk_.claimedByOther(q.experiment_id(), q.query_id());
  if (!by) {
    if (looking_noted_) {  // they rated another, quit or let the lease run out
      out_ << "\n  " << *looking_noted_ << " is no longer looking at query " << q.query_id()
           << ".\n";
      looking_noted_.reset();
      prompt();
    }
    return;
  }
  // Another expert's claim came first (both clients showed it at once): while this expert has
  // not started on it, a free query is shown instead, as the page does.
  const std::optional<PendingQuery> free = next();
  if (!started_ && free &&
      !desk_.claimedByOther(free->query.experiment_id(), free->query.query_id())) {
    out_ << "\n  " << *by << " is looking at query " << q.query_id() << " (claimed first); query "
         << free->query.query_id() << " is free.\n";
    return show(*free);
  }
  if (by != looking_noted_) {
    looking_noted_ = by;
    out_ << "\n  " << *by << " is looking at query " << q.query_id() << " too (claimed first).\n";
    prompt();
  }
}

void TtyExpert::prompt() {
  if (!current_) return;
  out_ << "Rating " << number(current_->query.scale_min()) << " .. "
       << number(current_->query.scale_max())
       << " (s skip, c can't judge, u undo, a N amend, r redraw, d demo, ! stop, ? help, q quit) > "
       << std::flush;
}

void TtyExpert::handle(const std::string& raw) {
  const std::string line = trim(raw);
  if (line == "q") {
    quit_ = true;
    return;
  }
  if (line == "?") {
    out_ << "  A number (Enter) rates the query shown; s skips it (it stays in the queue);\n"
            "  c: can't judge (it is not asked again and adds nothing to the model);\n"
            "  r redraws; q quits; h lists your ratings;\n"
            "  d: demonstration: a worker re-executes the episode shown (d N: episode N) with its\n"
            "  own omega and seed, and its trajectory is drawn when it arrives;\n"
            "  u takes back (undoes) your latest rating that stands; a VALUE amends it to VALUE,\n"
            "  a c to \"can't judge\" (the model uses a correction from its next iteration);\n"
            "  ! is the emergency stop: every robot of the experiment stops at once.\n";
    return prompt();
  }
  if (line == "!") {  // before anything else that might refuse: a stop always goes out
    const int bridges = desk_.emergencyStop("pressed in the terminal by " + desk_.expertId());
    out_ << "  EMERGENCY STOP sent: heard by " << bridges << " robot bridge(s) on the domain"
         << (bridges ? "; restart the bridge to move again.\n" : " (no robot is connected).\n")
         << std::flush;
    return prompt();
  }
  if (line == "u") return undo();
  if (line == "h") return history();
  if (line == "d" || line.rfind("d ", 0) == 0) return demonstrate(trim(line.substr(1)));
  if (line == "a" || line.rfind("a ", 0) == 0) return amendLast(trim(line.substr(1)));
  if (!current_) {
    if (!line.empty()) out_ << "  Nothing to rate yet.\n" << std::flush;
    return;
  }
  if (line.empty()) return prompt();
  if (line == "r") return show(*current_);
  if (line == "c") return rate(0.0, true);
  if (line == "s") {
    const Key key{current_->query.experiment_id(), current_->query.query_id()};
    ++skipped_[key];
    out_ << "  Skipped query " << key.second << "; it stays in the queue.\n";
    current_.reset();
    return;
  }
  const std::optional<double> v = parseNumber(line);
  if (!v) {
    out_ << "  '" << line << "' is not a number. ";
    return prompt();
  }
  if (*v < current_->query.scale_min() || *v > current_->query.scale_max()) {
    out_ << "  " << number(*v) << " is outside the scale. ";
    return prompt();
  }
  rate(*v);
}

void TtyExpert::rate(double value, bool cant_judge) {
  const arl::dds::RewardQuery& q = current_->query;
  const Key key{q.experiment_id(), q.query_id()};
  const double seconds = std::chrono::duration<double>(Clock::now() - shown_at_).count();
  const auto sent = Clock::now();
  PersonRating r{q.experiment_id(), q.query_id(), value, seconds, false};
  r.cant_judge = cant_judge;
  if (const std::optional<std::string> error = desk_.submit(r)) {
    out_ << "  Not sent: " << *error << ".\n";
    current_.reset();
    return;
  }
  const std::optional<AckEvent> ack = awaitAck(key);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
  if (!ack) {
    out_ << "  No answer from the reward service yet; the rating goes again when it asks.\n";
    current_.reset();
    return;
  }
  if (ack->verdict == arl::dds::RATING_ACCEPTED) {
    if (cant_judge) {
      out_ << "  Can't judge: recorded for query " << q.query_id() << "; episode " << q.episode_id()
           << " will not be asked again (round trip " << std::fixed << std::setprecision(0) << ms
           << " ms)\n"
           << std::defaultfloat;
      current_.reset();
      return;
    }
    out_ << "  Accepted: " << number(value) << " stored for query " << q.query_id()
         << " (round trip " << std::fixed << std::setprecision(0) << ms << " ms)\n"
         << std::defaultfloat;
    last_accepted_ = ack;
    current_.reset();
  } else {
    out_ << "  Not kept: " << ack->reason << ".\n";
    if (desk_.find(key.first, key.second)) return prompt();
    current_.reset();
  }
}

void TtyExpert::undo() {
  const auto sent = Clock::now();
  const auto [key, error] = desk_.undoLast();
  if (!key) {
    out_ << "  Not undone: " << error << ".\n";
    return prompt();
  }
  reportCorrection(*key, sent);
}

void TtyExpert::amendLast(const std::string& what) {
  const std::vector<OwnRating> mine = desk_.history();
  const auto last =
      std::find_if(mine.begin(), mine.end(), [](const OwnRating& r) { return !r.withdrawn(); });
  if (last == mine.end()) {
    out_ << "  Nothing to amend: no rating of yours stands.\n";
    return prompt();
  }
  const arl::dds::RewardQuery& q = last->query.query;
  const bool cant_judge = what == "c";
  const std::optional<double> v = cant_judge ? std::optional<double>(0.0) : parseNumber(what);
  if (!v) {
    out_ << "  Amend with 'a VALUE' (or 'a c' for can't judge); '" << what
         << "' is not a number.\n";
    return prompt();
  }
  if (!cant_judge && (*v < q.scale_min() || *v > q.scale_max())) {
    out_ << "  " << number(*v) << " is outside the scale " << number(q.scale_min()) << " .. "
         << number(q.scale_max()) << ".\n";
    return prompt();
  }
  const auto sent = Clock::now();
  if (const auto error = desk_.amend(q.experiment_id(), q.query_id(), *v, cant_judge)) {
    out_ << "  Not amended: " << *error << ".\n";
    return prompt();
  }
  reportCorrection(Key{q.experiment_id(), q.query_id()}, sent);
}

void TtyExpert::reportCorrection(const Key& key, const Clock::time_point& sent) {
  const std::optional<AckEvent> ack = awaitAck(key);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - sent).count();
  if (!ack) {
    out_ << "  No answer from the reward service about query " << key.second << " yet.\n";
  } else if (ack->verdict == arl::dds::RATING_WITHDRAWN) {
    out_ << "  Undone: your rating of query " << key.second << " is withdrawn (version "
         << ack->version << "); the learner may ask about the episode again (round trip "
         << std::fixed << std::setprecision(0) << ms << " ms)\n"
         << std::defaultfloat;
  } else if (ack->verdict == arl::dds::RATING_AMENDED) {
    out_ << "  Amended: query " << key.second << " is now "
         << (ack->cant_judge ? std::string("can't judge") : number(ack->rating)) << " (version "
         << ack->version << "); the model uses it from its next iteration (round trip "
         << std::fixed << std::setprecision(0) << ms << " ms)\n"
         << std::defaultfloat;
  } else {
    out_ << "  Not changed: " << ack->reason << ".\n";
  }
  prompt();
}

void TtyExpert::history() {
  const std::vector<OwnRating> mine = desk_.history();
  if (mine.empty()) out_ << "  No ratings yet.\n";
  for (const OwnRating& r : mine) {
    out_ << "  query " << r.query.query.query_id() << " (episode " << r.query.query.episode_id()
         << "):";
    for (std::size_t i = 0; i < r.versions.size(); ++i) {
      const OwnRating::Version& v = r.versions[i];
      out_ << (i ? " -> " : " ")
           << (v.withdrawn    ? std::string("withdrawn")
               : v.cant_judge ? std::string("can't judge")
                              : number(v.rating));
    }
    out_ << (r.versions.size() > 1 ? "  (amended)" : "") << "\n";
  }
  prompt();
}

void TtyExpert::demonstrate(const std::string& what) {
  std::string experiment;
  std::uint64_t episode = 0;
  std::optional<std::uint64_t> query;
  if (what.empty()) {
    if (!current_) {
      out_ << "  Nothing shown to demonstrate (d N asks for episode N).\n" << std::flush;
      return;
    }
    experiment = current_->query.experiment_id();
    episode = current_->query.episode_id();
    query = current_->query.query_id();
  } else {
    const std::optional<double> v = parseNumber(what);
    if (!v || *v < 0 || *v != std::floor(*v) || *v > 9e15) {
      out_ << "  'd " << what << "': name an episode number (or d alone for the one shown).\n";
      return prompt();
    }
    episode = static_cast<std::uint64_t>(*v);
    experiment = current_ ? current_->query.experiment_id() : desk_.experimentFilter();
    if (experiment.empty()) {
      out_ << "  Which experiment? Rate with --experiment, or ask while a query is shown.\n";
      return prompt();
    }
  }
  const auto [request, error] = desk_.requestDemonstration(experiment, episode, query);
  if (!request) {
    out_ << "  Demonstration not asked: " << error << ".\n";
    return prompt();
  }
  if (current_ && query) demo_of_[*request] = current_->query;
  out_ << "  Demonstration of episode " << episode << " asked for; it is drawn when it arrives.\n";
  prompt();
}

void TtyExpert::reportDemonstrations() {
  bool printed = false;
  for (const DemoEvent& d : desk_.demonstrations()) {
    if (d.sequence <= demo_seen_) continue;
    demo_seen_ = std::max(demo_seen_, d.sequence);
    const std::string what = "Demonstration of episode " + std::to_string(d.episode_id);
    switch (d.state) {
      case DemoEvent::State::kRequested:
        continue;
      case DemoEvent::State::kQueued:
        out_ << "\n  " << what << ": " << d.reason << "...\n";
        break;
      case DemoEvent::State::kRefused:
        out_ << "\n  " << what << " refused: " << d.reason << ".\n";
        break;
      case DemoEvent::State::kFailed:
        out_ << "\n  " << what << " failed: " << d.reason << ".\n";
        break;
      case DemoEvent::State::kDone: {
        const arl::dds::DisplayTrajectory& t = d.trajectory;
        out_ << "\n  " << what << " arrived: re-executed on " << d.worker_id << ", "
             << t.frame_count() << " frames over " << number(t.duration()) << " s (round trip "
             << std::fixed << std::setprecision(0) << d.round_trip_ms << " ms)"
             << std::defaultfloat;
        const auto q = demo_of_.find(d.request_id);
        if (q != demo_of_.end()) {
          const bool same = q->second.trajectory() == t;
          out_ << "; " << (same ? "identical to" : "differs from") << " the rollout of query "
               << q->second.query_id() << "\n";
          arl::dds::RewardQuery shown = q->second;
          shown.trajectory(t);
          if (!d.outcome.empty()) shown.outcome(d.outcome);
          out_ << drawRollout(shown);
          demo_of_.erase(q);
        } else {
          out_ << "\n";
          if (t.end_effector().size() >= 2) {
            const std::size_t n = t.end_effector().size();
            out_ << "  end effector from (" << number(t.end_effector()[0]) << ", "
                 << number(t.end_effector()[1]) << ") to (" << number(t.end_effector()[n - 2])
                 << ", " << number(t.end_effector()[n - 1]) << ")\n";
          }
        }
        break;
      }
    }
    printed = true;
  }
  if (printed) prompt();
  out_ << std::flush;  // it arrived between keystrokes: show it now, not with the next line
}

std::optional<AckEvent> TtyExpert::awaitAck(const Key& key) {
  const auto deadline = Clock::now() + 15s;
  while (Clock::now() < deadline && !shutdownRequested()) {
    for (const AckEvent& a : desk_.acksAfter(acks_seen_)) {
      acks_seen_ = a.sequence;
      if (a.experiment_id == key.first && a.query_id == key.second) return a;
    }
    desk_.waitForChange(desk_.version(), 20ms);
  }
  return std::nullopt;
}

int TtyExpert::run() {
  std::string buffer;
  out_ << "arl-expert tty: rating as " << desk_.expertId() << " ("
       << (desk_.experimentFilter().empty() ? "every experiment"
                                            : "experiment " + desk_.experimentFilter())
       << "). ? for help.\n"
       << std::flush;
  while (!quit_ && !shutdownRequested()) {
    if (current_ && !desk_.find(current_->query.experiment_id(), current_->query.query_id())) {
      out_ << "\n  Query " << current_->query.query_id()
           << " was answered elsewhere or withdrawn.\n";
      current_.reset();
    }
    if (current_ && Clock::now() - claimed_at_ > std::chrono::seconds(10)) {
      // Renews the claim while the query stays on screen (the lease is 30 s).
      desk_.claim(current_->query.experiment_id(), current_->query.query_id());
      claimed_at_ = Clock::now();
    }
    followClaims();
    if (!current_) {
      if (const std::optional<PendingQuery> p = next()) {
        show(*p);
      } else if (!waiting_shown_) {
        out_ << "Waiting for the learner's next query...\n" << std::flush;
        waiting_shown_ = true;
      }
    }
    reportDemonstrations();
    pollfd pfd{fd_, POLLIN, 0};
    if (::poll(&pfd, 1, 50) <= 0) continue;
    char chunk[256];
    const ssize_t n = ::read(fd_, chunk, sizeof chunk);
    if (n <= 0) break;              // end of input
    if (current_) started_ = true;  // typing on the query shown: it is no longer given away
    buffer.append(chunk, static_cast<std::size_t>(n));
    for (auto nl = buffer.find('\n'); nl != std::string::npos; nl = buffer.find('\n')) {
      const std::string line = buffer.substr(0, nl);
      buffer.erase(0, nl + 1);
      handle(line);
      out_ << std::flush;
      if (quit_) break;
    }
    if (buffer.size() > 4096) buffer.clear();  // not a line a person types
  }
  // The query shown is free for the others at once, not when the lease runs out.
  desk_.release(std::chrono::milliseconds(1000));
  out_ << "\n" << std::flush;
  return 0;
}

}  // namespace arl
