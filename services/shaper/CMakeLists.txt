# bolter-shaper: per-joint input shaping of the planner's setpoints (its per-tick channel is common/loop).
add_executable(bolter-shaper src/main.cpp)
target_link_libraries(bolter-shaper PRIVATE bolter::loop bolter_service_setup
  bolter_service_runtime fmt::fmt)
bolter_warnings(bolter-shaper)
target_link_libraries(bolter-shaper PRIVATE bolter::log)
