# MAVLink codec: framing, parser (fuzzed), and the cross-check against node-mavlink.
find_package(nlohmann_json 3 REQUIRED)
add_library(slung_mavlink_test_support STATIC message_visit.cpp)
target_link_libraries(slung_mavlink_test_support PUBLIC slung::mavlink nlohmann_json::nlohmann_json)
slung_set_warnings(slung_mavlink_test_support)

slung_add_gtest(slung_mavlink_tests SOURCES codec_test.cpp parser_test.cpp fuzz_test.cpp
                LIBS slung_mavlink_test_support ALLOC_COUNTER)

# The independent implementation runs on node; without node the tests skip with a message.
find_program(SLUNG_NODE_EXECUTABLE node)
if(NOT SLUNG_NODE_EXECUTABLE)
  set(SLUNG_NODE_EXECUTABLE "")
  message(STATUS "node not found: the node-mavlink cross-check will be skipped")
endif()
slung_add_gtest(slung_mavlink_node_tests SOURCES node_crosscheck_test.cpp LIBS slung_mavlink_test_support)
target_compile_definitions(slung_mavlink_node_tests PRIVATE SLUNG_NODE_EXECUTABLE="${SLUNG_NODE_EXECUTABLE}")
