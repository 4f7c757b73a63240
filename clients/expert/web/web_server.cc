#include "clients/expert/web/web_server.h"

#include <httplib.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "clients/expert/web/access_token.h"
#include "clients/expert/web/query_view.h"
#include "clients/expert/web/web_assets.h"

namespace arl {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr std::size_t kMaxBody = 4096;  // a rating is a few dozen bytes
constexpr std::size_t kMaxExperimentId = 256;
constexpr double kMaxExpertMs = 7.0 * 24 * 3600 * 1000;  // a week: anything longer is a bad clock

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void refuse(httplib::Response& res, int status, const std::string& why) {
  reply(res, status, json{{"ok", false}, {"error", why}});
}

std::string stateEvent(const RatingDesk& desk) {
  json queries = json::array();
  for (const PendingQuery& p : desk.pending()) {
    json v = queryView(p);
    const auto by = desk.claimedByOther(p.query.experiment_id(), p.query.query_id());
    v["claimed_by"] = by ? json(*by) : json(nullptr);
    queries.push_back(std::move(v));
  }
  json acks = json::array();
  const std::vector<AckEvent> all = desk.acksAfter(0);
  const std::size_t first = all.size() > 50 ? all.size() - 50 : 0;
  for (std::size_t i = first; i < all.size(); ++i) acks.push_back(ackView(all[i]));
  json answered = json::array();
  const std::vector<Answered> by = desk.answered();
  for (std::size_t i = by.size() > 50 ? by.size() - 50 : 0; i < by.size(); ++i) {
    answered.push_back({{"experiment_id", by[i].experiment_id},
                        {"query_id", by[i].query_id},
                        {"by", by[i].expert_id}});
  }
  json experiments = json::array();
  for (const arl::dds::ExperimentStatus& s : desk.experiments()) {
    experiments.push_back({{"experiment_id", s.experiment_id()},
                           {"task", s.task()},
                           {"iteration", s.iteration()},
                           {"rollouts", s.rollouts()},
                           {"total_rollouts", s.total_rollouts()},
                           {"queries", s.queries()},
                           {"query_budget", s.query_budget()},
                           {"mean_predicted_reward", s.mean_predicted_reward()},
                           {"asking", s.asking()},
                           {"finished", s.finished()}});
  }
  json history = json::array();
  const std::vector<OwnRating> own = desk.history();
  for (std::size_t i = 0; i < own.size() && i < 50; ++i) history.push_back(ownView(own[i]));
  json demos = json::array();
  const std::vector<DemoEvent> asked = desk.demonstrations();
  // The latest few: each done one carries its trajectory.
  for (std::size_t i = asked.size() > 5 ? asked.size() - 5 : 0; i < asked.size(); ++i) {
    demos.push_back(demoView(asked[i]));
  }
  const json state{{"expert_id", desk.expertId()}, {"demonstrations", demos},
                   {"experiments", experiments},   {"history", history},
                   {"answered", answered},         {"experiment_filter", desk.experimentFilter()},
                   {"queries", queries},           {"acks", acks}};
  return "event: state\ndata: " + state.dump() + "\n\n";
}

// The fields of an amendment request: which query, and the new value (or "can't judge").
struct AmendBody {
  std::string experiment_id;
  std::uint64_t query_id = 0;
  double rating = 0.0;
  bool cant_judge = false;
};

std::optional<std::string> parseAmend(const std::string& text, AmendBody& out) {
  json body;
  try {
    body = json::parse(text);
  } catch (const json::exception&) {
    return "the request is not JSON";
  }
  if (!body.is_object()) return "the request is not a JSON object";
  const auto e = body.find("experiment_id"), q = body.find("query_id"), r = body.find("rating"),
             c = body.find("cant_judge");
  if (e == body.end() || !e->is_string() || e->get_ref<const std::string&>().size() > 256) {
    return "experiment_id must be a string of at most 256 characters";
  }
  if (q == body.end() || !q->is_number_unsigned()) return "query_id must be a non-negative integer";
  if (c != body.end() && !c->is_boolean()) return "cant_judge must be true or false";
  out.experiment_id = e->get<std::string>();
  out.query_id = q->get<std::uint64_t>();
  out.cant_judge = c != body.end() && c->get<bool>();
  if (!out.cant_judge) {
    if (r == body.end() || !r->is_number() || !std::isfinite(r->get<double>())) {
      return "the rating must be a finite number";
    }
    out.rating = r->get<double>();
  }
  return std::nullopt;
}

}  // namespace

WebOptions parseListen(const std::string& listen) {
  const auto colon = listen.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == listen.size()) {
    throw std::invalid_argument("--listen '" + listen +
                                "': expected HOST:PORT, e.g. 127.0.0.1:8080");
  }
  WebOptions o;
  o.host = listen.substr(0, colon);
  const std::string port = listen.substr(colon + 1);
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 ||
      std::stoi(port) > 65535) {
    throw std::invalid_argument("--listen '" + listen + "': the port must be 0..65535");
  }
  o.port = std::stoi(port);
  return o;
}

WebServer::WebServer(RatingDesk& desk, WebOptions options)
    : desk_(desk), options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {
  // Each open page holds one thread for its event stream: more than the default pool of 8.
  server_->new_task_queue = [] { return new httplib::ThreadPool(32); };
  server_->set_payload_max_length(kMaxBody);
  routes();
}

WebServer::~WebServer() { stop(); }

void WebServer::routes() {
  if (!options_.token.empty()) {
    // Every request, the page itself included, shows the token: in the page's URL (?token=, the
    // link the expert is given), then in the cookie set from it, or in an Authorization header.
    server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      std::string given;
      if (req.has_param("token")) {
        given = req.get_param_value("token");
      } else if (req.has_header("Authorization")) {
        const std::string h = req.get_header_value("Authorization");
        if (h.rfind("Bearer ", 0) == 0) given = h.substr(7);
      } else {
        const std::string cookies = req.get_header_value("Cookie");
        const auto at = cookies.find("arl_token=");
        if (at != std::string::npos) {
          const auto end = cookies.find(';', at);
          given = cookies.substr(at + 10, end == std::string::npos ? end : end - at - 10);
        }
      }
      if (!sameSecret(given, options_.token)) {
        refuse(
            res, 401,
            given.empty() ? "this page needs its access token (?token=...)" : "wrong access token");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (req.has_param("token")) {
        res.set_header("Set-Cookie",
                       "arl_token=" + options_.token + "; HttpOnly; SameSite=Strict; Path=/");
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
  }
  for (const WebAsset& a : webAssets()) {
    const std::string path = a.path == std::string("index.html") ? "/" : "/" + std::string(a.path);
    server_->Get(path, [a](const httplib::Request&, httplib::Response& res) {
      res.set_content(reinterpret_cast<const char*>(a.data), a.size, a.content_type);
      res.set_header("Cache-Control", "no-cache");
    });
  }

  server_->Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-cache");
    res.set_header("X-Accel-Buffering", "no");
    auto seen = std::make_shared<std::uint64_t>(0);
    res.set_chunked_content_provider(
        "text/event-stream", [this, seen](std::size_t, httplib::DataSink& sink) {
          if (stopping_) return false;
          const std::uint64_t now = desk_.waitForChange(*seen, 10s);
          if (stopping_) return false;
          std::string msg;
          if (now == *seen) {
            msg = ": still here\n\n";  // lets both ends notice a dead connection
          } else {
            *seen = now;
            msg = stateEvent(desk_);
          }
          return sink.write(msg.data(), msg.size());
        });
  });

  server_->Post("/api/rate", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > kMaxBody) return refuse(res, 413, "request too large");
    json body;
    try {
      body = json::parse(req.body);
    } catch (const json::exception&) {
      return refuse(res, 400, "the request is not JSON");
    }
    if (!body.is_object()) return refuse(res, 400, "the request is not a JSON object");
    const auto field = [&](const char* name) -> const json* {
      const auto it = body.find(name);
      return it == body.end() ? nullptr : &*it;
    };
    const json* experiment = field("experiment_id");
    const json* query = field("query_id");
    const json* rating = field("rating");
    const json* expert_ms = field("expert_ms");
    const json* visible = field("prediction_visible");
    const json* cant = field("cant_judge");
    if (cant && !cant->is_boolean()) return refuse(res, 400, "cant_judge must be true or false");
    const bool cant_judge = cant && cant->get<bool>();
    if (!experiment || !experiment->is_string() ||
        experiment->get_ref<const std::string&>().size() > kMaxExperimentId) {
      return refuse(res, 400, "experiment_id must be a string of at most 256 characters");
    }
    if (!query || !query->is_number_unsigned()) {
      return refuse(res, 400, "query_id must be a non-negative integer");
    }
    if (!cant_judge && (!rating || !rating->is_number() || !std::isfinite(rating->get<double>()))) {
      return refuse(res, 400, "the rating must be a finite number");
    }
    if (!expert_ms || !expert_ms->is_number() || !std::isfinite(expert_ms->get<double>()) ||
        expert_ms->get<double>() < 0.0 || expert_ms->get<double>() > kMaxExpertMs) {
      return refuse(res, 400, "expert_ms must be a number of milliseconds between 0 and a week");
    }
    if (visible && !visible->is_boolean()) {
      return refuse(res, 400, "prediction_visible must be true or false");
    }
    const std::string& experiment_id = experiment->get_ref<const std::string&>();
    const auto query_id = query->get<std::uint64_t>();
    const std::optional<PendingQuery> p = desk_.find(experiment_id, query_id);
    if (!p) {
      return refuse(res, 404,
                    "query " + std::to_string(query_id) + " is not pending (answered, or unknown)");
    }
    const double r = cant_judge ? 0.0 : rating->get<double>();
    if (!cant_judge && (r < p->query.scale_min() || r > p->query.scale_max())) {
      std::ostringstream why;
      why << "rating " << r << " is outside the scale [" << p->query.scale_min() << ", "
          << p->query.scale_max() << "]";
      return refuse(res, 400, why.str());
    }
    PersonRating person{experiment_id, query_id, r, expert_ms->get<double>() / 1000.0,
                        visible && visible->get<bool>()};
    person.cant_judge = cant_judge;
    const std::optional<std::string> error = desk_.submit(person);
    if (error) return refuse(res, 409, *error);
    reply(res, 200, json{{"ok", true}});
  });

  // Amend one of this expert's accepted ratings: a new version naming the one it replaces.
  server_->Post("/api/amend", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > kMaxBody) return refuse(res, 413, "request too large");
    AmendBody a;
    if (const auto error = parseAmend(req.body, a)) return refuse(res, 400, *error);
    const std::optional<OwnRating> own = desk_.own(a.experiment_id, a.query_id);
    if (!own) {
      return refuse(res, 404,
                    "query " + std::to_string(a.query_id) + " has no accepted rating of yours");
    }
    const arl::dds::RewardQuery& q = own->query.query;
    if (!a.cant_judge && (a.rating < q.scale_min() || a.rating > q.scale_max())) {
      std::ostringstream why;
      why << "rating " << a.rating << " is outside the scale [" << q.scale_min() << ", "
          << q.scale_max() << "]";
      return refuse(res, 400, why.str());
    }
    if (const auto error = desk_.amend(a.experiment_id, a.query_id, a.rating, a.cant_judge)) {
      return refuse(res, 409, *error);
    }
    reply(res, 200, json{{"ok", true}});
  });

  // Undo: takes back this expert's latest rating that still stands.
  server_->Post("/api/undo", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > kMaxBody) return refuse(res, 413, "request too large");
    const auto [key, error] = desk_.undoLast();
    if (!key) return refuse(res, 409, error);
    reply(res, 200, json{{"ok", true}, {"experiment_id", key->first}, {"query_id", key->second}});
  });

  // The query the page shows now (renewed by the page while it stays shown), or none.
  server_->Post("/api/claim", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > kMaxBody) return refuse(res, 413, "request too large");
    json body;
    try {
      body = json::parse(req.body);
    } catch (const json::exception&) {
      return refuse(res, 400, "the request is not JSON");
    }
    if (!body.is_object()) return refuse(res, 400, "the request is not a JSON object");
    if (body.contains("release")) {
      if (!body["release"].is_boolean()) return refuse(res, 400, "release must be true or false");
      if (body["release"].get<bool>()) {
        desk_.release();
        return reply(res, 200, json{{"ok", true}});
      }
    }
    const auto experiment = body.find("experiment_id");
    const auto query = body.find("query_id");
    if (experiment == body.end() || !experiment->is_string() ||
        experiment->get_ref<const std::string&>().size() > kMaxExperimentId) {
      return refuse(res, 400, "experiment_id must be a string of at most 256 characters");
    }
    if (query == body.end() || !query->is_number_unsigned()) {
      return refuse(res, 400, "query_id must be a non-negative integer");
    }
    const std::string& e = experiment->get_ref<const std::string&>();
    const auto q = query->get<std::uint64_t>();
    if (!desk_.find(e, q)) {
      return refuse(res, 404, "query " + std::to_string(q) + " is not pending");
    }
    desk_.claim(e, q);
    reply(res, 200, json{{"ok", true}});
  });

  // Demonstration on request: the query shown (or, with episode_id, any episode of a known
  // experiment) re-executed by a worker through arl-policy; the answer arrives in the state.
  server_->Post("/api/demonstrate", [this](const httplib::Request& req, httplib::Response& res) {
    if (req.body.size() > kMaxBody) return refuse(res, 413, "request too large");
    json body;
    try {
      body = json::parse(req.body);
    } catch (const json::exception&) {
      return refuse(res, 400, "the request is not JSON");
    }
    if (!body.is_object()) return refuse(res, 400, "the request is not a JSON object");
    const auto experiment = body.find("experiment_id");
    const auto query = body.find("query_id");
    const auto episode = body.find("episode_id");
    if (experiment == body.end() || !experiment->is_string() ||
        experiment->get_ref<const std::string&>().size() > kMaxExperimentId) {
      return refuse(res, 400, "experiment_id must be a string of at most 256 characters");
    }
    const std::string& e = experiment->get_ref<const std::string&>();
    std::optional<std::uint64_t> query_id;
    std::uint64_t episode_id = 0;
    if (query != body.end()) {
      if (!query->is_number_unsigned()) {
        return refuse(res, 400, "query_id must be a non-negative integer");
      }
      query_id = query->get<std::uint64_t>();
      // A pending query, or one this expert rated (the viewer can show either).
      if (const auto p = desk_.find(e, *query_id)) {
        episode_id = p->query.episode_id();
      } else if (const auto own = desk_.own(e, *query_id)) {
        episode_id = own->query.query.episode_id();
      } else {
        return refuse(res, 404,
                      "query " + std::to_string(*query_id) + " is neither pending nor yours");
      }
    } else if (episode != body.end()) {
      if (!episode->is_number_unsigned()) {
        return refuse(res, 400, "episode_id must be a non-negative integer");
      }
      episode_id = episode->get<std::uint64_t>();
      const auto known = desk_.experiments();
      if (std::none_of(known.begin(), known.end(), [&](const arl::dds::ExperimentStatus& s) {
            return s.experiment_id() == e;
          })) {
        return refuse(res, 404, "experiment '" + e + "' is not running on this domain");
      }
    } else {
      return refuse(res, 400, "name the query_id (or the episode_id) to demonstrate");
    }
    const auto [request, error] = desk_.requestDemonstration(e, episode_id, query_id);
    if (!request) return refuse(res, 409, error);
    reply(res, 200, json{{"ok", true}, {"request_id", *request}, {"episode_id", episode_id}});
  });

  // The emergency stop: honoured whatever the body says (an empty or odd reason still stops the
  // robot); the reason is only cut to a sane length.
  server_->Post("/api/estop", [this](const httplib::Request& req, httplib::Response& res) {
    std::string reason = "pressed on the rating page";
    if (!req.body.empty() && req.body.size() <= kMaxBody) {
      try {
        const json body = json::parse(req.body);
        if (body.is_object() && body.contains("reason") && body["reason"].is_string() &&
            !body["reason"].get_ref<const std::string&>().empty()) {
          reason = body["reason"].get<std::string>().substr(0, 200);
        }
      } catch (const json::exception&) {
      }
    }
    const int bridges = desk_.emergencyStop(reason);
    std::cerr << "[arl-expert] EMERGENCY STOP pressed on the page (" << reason << "): " << bridges
              << " robot bridge(s) on the domain heard it\n";
    reply(res, 200, json{{"ok", true}, {"bridges", bridges}});
  });
}

std::string WebServer::start() {
  int port = options_.port;
  if (port == 0) {
    port = server_->bind_to_any_port(options_.host);
    if (port < 0) throw std::runtime_error("cannot listen on " + options_.host);
  } else if (!server_->bind_to_port(options_.host, port)) {
    throw std::runtime_error("cannot listen on " + options_.host + ":" + std::to_string(port) +
                             " (in use, or not an address of this machine)");
  }
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  return "http://" + options_.host + ":" + std::to_string(port) + "/";
}

void WebServer::stop() {
  if (stopping_.exchange(true)) return;
  desk_.wakeAll();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace arl
