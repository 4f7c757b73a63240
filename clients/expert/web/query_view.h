// What the rating page needs to show a query, as JSON: the query itself, and the task's scene
// resolved from its config (the five-link arm's link length, the via point it should pass and
// the end-effector position of the DMP goal; the via-point task's via points, start and goal;
// the grasping task's hand geometry, the palm's height per frame and the object).
// The page only draws; every number it draws comes from here.
#pragma once

#include <nlohmann/json.hpp>

#include "clients/expert/rating_desk.h"

namespace arl {

nlohmann::json queryView(const PendingQuery& p);
nlohmann::json ackView(const AckEvent& a);
// A demonstration this client asked for; the fresh trajectory once it is done.
nlohmann::json demoView(const DemoEvent& d);
nlohmann::json trajectoryView(const arl::dds::DisplayTrajectory& t);
// One of the expert's own ratings with its versions (the page's history, amend and undo).
nlohmann::json ownView(const OwnRating& r);
// The verdict in plain words ("accepted", "already rated by alice", ...).
std::string verdictWords(const AckEvent& a);

}  // namespace arl
