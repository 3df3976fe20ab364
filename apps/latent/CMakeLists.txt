# The command line as a library (everything but main.cpp), so that the command-line fuzzer parses
# argument vectors through exactly the code the tool runs.
file(GLOB cli_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
list(REMOVE_ITEM cli_srcs "${CMAKE_CURRENT_SOURCE_DIR}/main.cpp")
add_library(latent_cli_lib STATIC ${cli_srcs})
target_include_directories(latent_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(latent_cli_lib PUBLIC latent::latent CLI11::CLI11 fmt::fmt)
latent_set_warnings(latent_cli_lib)

add_executable(latent_cli main.cpp)
set_target_properties(latent_cli PROPERTIES OUTPUT_NAME latent RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(latent_cli PRIVATE latent_cli_lib)
latent_set_warnings(latent_cli)
