deconflict_library(optimizers DEPS deconflict_problems deconflict_seeders)
# The outside libraries are private: each is included by one adapter .cpp only.
target_link_libraries(deconflict_optimizers PRIVATE NLopt::nlopt Ceres::ceres Pagmo::pagmo)
