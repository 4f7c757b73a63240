// A task's scene (sim/scene.h) as a standalone SVG figure: what `arl plot --scene` writes. Any
// task, no task code: chains drawn at a spread of frames fading from light (early) to dark
// (late), tracks as paths, paths, objects at their first and last frame, markers with labels,
// forces with the outcome's values, the axes' names, the outcome and the phases as text.
#pragma once

#include <string>

#include <Eigen/Core>

#include "sim/scene.h"

namespace arl {

// `outcome` gives the values of the scene's forces and of its outcome names (empty: none).
std::string sceneSvg(const Scene& scene, const Eigen::VectorXd& outcome, const std::string& title);

}  // namespace arl
