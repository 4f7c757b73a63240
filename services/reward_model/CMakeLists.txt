# arl_reward_model: GP reward model, acquisition functions and the acquisition algorithm.
add_library(arl_reward_model STATIC
  hyperparameters.cc
  kernel.cc
  reward_model.cc
  acquisition_function.cc
  probability_of_improvement.cc
  expected_improvement.cc
  upper_confidence_bound.cc
  gp_hedge.cc
  sample_weights.cc
  weight_uncertainty.cc
  expected_policy_divergence.cc
  acquisition_algorithm.cc
  make_acquisition_function.cc)
target_include_directories(arl_reward_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_reward_model PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt_cxx)
arl_warnings(arl_reward_model)
