# The tick contract across the stages that apply it (no DDS: the components alone).
bolter_add_unit_test(tick_contract_test
  SOURCES tick_contract_test.cpp
  LIBS bolter::loop bolter_planner_adapter bolter::config)
target_compile_definitions(tick_contract_test PRIVATE
  BOLTER_PARAMS_FILE="${BOLTER_SOURCE_DIR}/deploy/params/joints.yaml")
