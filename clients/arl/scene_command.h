// `arl plot --scene CONFIG`: the task of a config run once at omega = 0 (seed 1) and its scene
// written as an SVG figure (clients/arl/scene_svg.h), for any registered task.
#pragma once

#include <string>
#include <vector>

namespace arl {

int runSceneCommand(const std::string& config, const std::vector<std::string>& sets,
                    const std::string& out);

}  // namespace arl
