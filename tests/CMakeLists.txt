include(GoogleTest)

add_library(dribble_test_support INTERFACE)
target_include_directories(dribble_test_support INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(dribble_test_support INTERFACE
  DRIBBLE_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

set(model_libs dribble_model dribble_test_support)
set(cli_libs dribble_cli_lib dribble_test_support)

dribble_add_test(ballistic_flight_test SOURCES ballistic_flight_test.cpp LIBS ${model_libs})
dribble_add_test(floor_contact_test SOURCES floor_contact_test.cpp LIBS ${model_libs})
dribble_add_test(cantilever_test SOURCES cantilever_test.cpp LIBS ${model_libs})
dribble_add_test(lugre_test SOURCES lugre_test.cpp LIBS ${model_libs})
dribble_add_test(quaternion_test SOURCES quaternion_test.cpp LIBS ${model_libs})
dribble_add_test(event_location_test SOURCES event_location_test.cpp LIBS ${model_libs})
dribble_add_test(dof_consistency_test SOURCES dof_consistency_test.cpp LIBS ${model_libs})
dribble_add_test(energy_balance_test SOURCES energy_balance_test.cpp LIBS ${model_libs})
dribble_add_test(hand_trajectory_test SOURCES hand_trajectory_test.cpp LIBS ${model_libs})
dribble_add_test(jacobian_test SOURCES jacobian_test.cpp LIBS ${model_libs})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study_test.cpp)
  dribble_add_test(study_test SOURCES study_test.cpp LIBS ${cli_libs})
endif()
dribble_add_test(cli_test SOURCES cli_test.cpp LIBS ${cli_libs})
