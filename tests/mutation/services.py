#!/usr/bin/env python3
"""Mutation check of the service code (issue 21, item 8): the store's durability settings, the
rating verdicts, the per-sender budget, the reward journal's replay on resume, the dispatcher's
worker leases and claims, the rating page's access token, the hardware bridge's limits in every
direction and the worker filter. Each mutation is a realistic bug in code the unit tests reach;
run.py's machinery applies it, rebuilds the unit tests only (target arl_unit_tests), runs
`ctest -L unit` and restores the file. A mutation that no test catches is SURVIVED (exit 1).

Usage: tests/mutation/services.py SOURCE_DIR BUILD_DIR [NAME ...]
  as run.py (SOURCE_DIR a git checkout without uncommitted changes to the mutated files)."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import run  # noqa: E402

STORE = "services/store/experiment_store.cc"
SQLITE = "services/store/sqlite.cc"
VERDICT = "services/reward_model/service/rating_verdict.cc"
BUDGET = "services/reward_model/service/sender_budget.cc"
JOURNAL = "services/reward_model/service/reward_journal.cc"
DISPATCH = "services/policy_search/service/dispatcher.cc"
TOKEN = "clients/expert/web/access_token.cc"
LIMITS = "hardware/bridge/joint_limits.cc"
FRAMES = "hardware/bridge/frame_socket.cc"
FILTER = "services/common/dds/worker_filter.cc"

# name, file, original text (must occur exactly once), mutated text, what the bug is
MUTATIONS = [
    # --- the store's durability settings
    ("store-synchronous-normal", STORE, 'db_.exec("PRAGMA synchronous=FULL");',
     'db_.exec("PRAGMA synchronous=NORMAL");',
     "the store syncs the log at checkpoints only: a power cut loses committed ratings"),
    ("store-no-wal", STORE, 'db_.exec("PRAGMA journal_mode=WAL");',
     'db_.exec("PRAGMA journal_mode=DELETE");',
     "the store left in rollback-journal mode (readers block the writer)"),
    ("store-foreign-keys-off", STORE, 'db_.exec("PRAGMA foreign_keys=ON");',
     'db_.exec("PRAGMA foreign_keys=OFF");',
     "foreign keys unchecked: a rating of a query never asked is stored"),
    ("store-no-busy-wait", SQLITE, "sqlite3_busy_timeout(db, busy_ms);",
     "sqlite3_busy_timeout(db, busy_ms / 1000);",
     "the busy time-out taken in seconds: a write fails at once on another connection's lock"),
    # --- rating verdicts
    ("verdict-below-scale-accepted", VERDICT,
     "(rating.rating() < c.scale_min || rating.rating() > c.scale_max)",
     "(rating.rating() > c.scale_max)", "a rating below the scale is stored"),
    ("verdict-infinity-out-of-range", VERDICT, "!std::isfinite(rating.rating())",
     "std::isnan(rating.rating())", "an infinite rating refused as out of range, not as not finite"),
    ("verdict-cant-judge-duplicate", VERDICT,
     " || (rating.cant_judge() && std::isnan(c.kept->rating))", "",
     "the same expert's repeated \"can't judge\" refused as already rated (its ack was lost)"),
    # --- sender budgets
    ("budget-refill-uncapped", BUDGET,
     "std::min(burst_, b.tokens + rate_ * std::chrono::duration<double>(now - b.last).count())",
     "b.tokens + rate_ * std::chrono::duration<double>(now - b.last).count()",
     "the refill is not capped at the burst (an idle sender saves up a flood)"),
    ("budget-refill-from-first-call", BUDGET, "    b.last = now;\n", "",
     "the refill counted from the bucket's creation each time, not from the last call"),
    ("budget-fractional-token", BUDGET, "if (b.tokens >= 1.0) {", "if (b.tokens > 0.0) {",
     "a fraction of a token lets a refusal through"),
    ("budget-shared-bucket", BUDGET, "buckets_.try_emplace(sender, Bucket{burst_, now})",
     "buckets_.try_emplace(sender.substr(0, 0), Bucket{burst_, now})",
     "every sender keyed alike (its key cut to nothing): a flood silences every expert"),
    ("budget-dropped-not-reset", BUDGET, "  dropped_ = 0;\n", "",
     "takeDropped does not reset the count (every drop reported again and again)"),
    # --- the journal's replay on resume
    ("journal-query-id-reused", JOURNAL, "std::max(next_query_id_, q.query_id + 1)",
     "std::max(next_query_id_, q.query_id)", "a resumed service re-uses the last stored query id"),
    ("journal-replay-reversed", JOURNAL, "unreplayed_[q.iteration].push_back(q);",
     "unreplayed_[q.iteration].push_front(q);",
     "the stored queries replayed last-asked first"),
    ("journal-replay-forgets-rating", JOURNAL,
     "if (r != ratings_.end()) slot.rating = r->second.rating;",
     "if (false && r != ratings_.end()) slot.rating = r->second.rating;",
     "a stored rating is asked for again on resume"),
    ("journal-cant-judge-lost", JOURNAL, 'r.kind == "rating" || r.kind == store::kCantJudgeKind',
     'r.kind == "rating"', "a stored \"can't judge\" is asked for again on resume"),
    ("journal-replay-mismatch-ignored", JOURNAL, "if (q.episode_id != episode_id) {",
     "if (false) {", "a replay that disagrees with the store goes on with the wrong query"),
    ("journal-config-unchecked", JOURNAL, "if (info.config_text != configText(config)) {",
     "if (false) {", "a store written with another configuration is resumed"),
    ("journal-query-not-stored", JOURNAL, "  if (store_)\n    store_->recordQuery(",
     "  if (false)\n    store_->recordQuery(", "a new query is published without being stored"),
    # --- claims and their leases (the dispatcher's workers)
    ("lease-is-rollout-timeout", DISPATCH, "now - it->second.last_seen > options_.worker_lease",
     "now - it->second.last_seen > options_.rollout_timeout",
     "a silent worker is lost only after the rollout time-out, not its lease"),
    ("lost-worker-keeps-claim", DISPATCH,
     "if (auto a = assignees_.find(id); a != assignees_.end()) a->second.erase(it->first);",
     "if (auto a = assignees_.find(id); false && a != assignees_.end()) a->second.erase(it->first);",
     "a lost worker keeps its claim on its episodes (its late result is accepted)"),
    # --- the page's access token
    ("token-loopback-byte-order", TOKEN, "(ntohl(a.s_addr) >> 24) == 127",
     "(a.s_addr >> 24) == 127", "the loopback check reads the address in network byte order"),
    ("token-loopback-prefix", TOKEN,
     "in_addr a{};\n  return inet_pton(AF_INET, host.c_str(), &a) == 1 && (ntohl(a.s_addr) >> 24) == 127;",
     'return host.rfind("127.", 0) == 0;',
     "any host name beginning with \"127.\" counts as loopback (the page open without a token)"),
    ("token-length-off-by-one", TOKEN, "if (t.size() < 16) {", "if (t.size() < 15) {",
     "a 15-character token accepted"),
    ("token-trim-drops-last", TOKEN, 't.find_last_not_of(" \\t\\r\\n") - a + 1',
     't.find_last_not_of(" \\t\\r\\n") - a', "trimming cuts the token's last character"),
    ("token-compare-last-byte", TOKEN, "diff |= static_cast<unsigned char>(x ^ y);",
     "diff = static_cast<unsigned char>(x ^ y);", "the comparison only looks at the last byte"),
    # --- the bridge's limits in every direction
    ("bridge-position-min-mirrored", LIMITS, "if (q < l.position_min[j])",
     "if (q < -l.position_max[j])", "the lower position bound taken as the mirrored upper one"),
    ("bridge-position-max-strict", LIMITS, "if (q > l.position_max[j])",
     "if (q >= l.position_max[j])", "a position at the upper bound refused (off by one)"),
    ("bridge-position-min-strict", LIMITS, "if (q < l.position_min[j])",
     "if (q <= l.position_min[j])", "a position at the lower bound refused (off by one)"),
    ("bridge-velocity-one-sided", LIMITS, "if (std::abs(v) > l.velocity_max[j])",
     "if (v > l.velocity_max[j])", "a negative velocity is not limited"),
    ("bridge-acceleration-one-sided", LIMITS, "if (std::abs(a) > l.acceleration_max[j]) {",
     "if (a > l.acceleration_max[j]) {", "a deceleration is not limited"),
    ("bridge-velocity-nan", LIMITS, "!std::isfinite(q) || !std::isfinite(v)", "!std::isfinite(q)",
     "a NaN velocity passes every comparison"),
    ("bridge-send-unlimited", FRAMES, "if (body.size() > kMaxFrameBytes) {", "if (false) {",
     "the bridge sends a frame beyond the protocol's maximum"),
    ("bridge-receive-limit-strict", FRAMES, "if (n > kMaxFrameBytes) {",
     "if (n >= kMaxFrameBytes) {", "a frame of exactly the maximum is refused (off by one)"),
    # --- the worker filter
    ("filter-skips-episode-id", FILTER, "cdr >> experiment_id >> episode_id >> worker_id;",
     "cdr >> experiment_id >> worker_id >> episode_id;",
     "the filter reads the members out of order (worker_id where episode_id is)"),
    ("filter-unquote-off-by-one", FILTER, "s = s.substr(1, s.size() - 2);",
     "s = s.substr(1, s.size() - 1);", "the quoted id keeps its closing quote (no request passes)"),
    ("filter-new-parameters-ignored", FILTER,
     "    static_cast<WorkerFilter*>(filter)->setWorkerId(id);\n", "",
     "new parameters for an existing filter are ignored"),
]

if __name__ == "__main__":
    run.main(MUTATIONS, target="arl_unit_tests", usage=__doc__)
