# arl_policy_search: the Gaussian policy, the PolicyLearner interface and REPS.
add_library(arl_policy_search STATIC
  gaussian_policy.cc
  reps.cc
  policy_search.cc)
target_include_directories(arl_policy_search PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arl_policy_search PUBLIC Eigen3::Eigen PRIVATE NLopt::nlopt_cxx)
arl_warnings(arl_policy_search)
