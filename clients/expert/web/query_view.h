// What the rating page needs to show a query, as JSON: the query itself, and the task's scene
// (sim/scene.h) resolved from its config through the task registry (clients/expert/
// query_scene.h), serialized primitive by primitive: the page draws any task from it with no
// task code. Every number it draws comes from here.
#pragma once

#include <nlohmann/json.hpp>

#include "clients/expert/rating_desk.h"

namespace arl {

// sim/scene.h, not included here: web_server.cc includes this after cpp-httplib, whose macros
// break Eigen's headers.
struct Scene;

nlohmann::json queryView(const PendingQuery& p);
nlohmann::json ackView(const AckEvent& a);
// A demonstration this client asked for; the fresh trajectory once it is done.
nlohmann::json demoView(const DemoEvent& d);
nlohmann::json trajectoryView(const arl::dds::DisplayTrajectory& t);
// A scene as the page reads it: every primitive with its points in world units, chains as one
// list of points per frame, and "kind", the task's registry name, added by queryView.
nlohmann::json sceneView(const Scene& s);
// One of the expert's own ratings with its versions (the page's history, amend and undo).
nlohmann::json ownView(const OwnRating& r);
// The verdict in plain words ("accepted", "already rated by alice", ...).
std::string verdictWords(const AckEvent& a);

}  // namespace arl
