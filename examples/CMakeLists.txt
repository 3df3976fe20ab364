# Every examples/*.cpp is one runnable program: example_<name>.
file(GLOB example_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(src IN LISTS example_srcs)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE latent::latent fmt::fmt)
  latent_set_warnings(example_${name})
endforeach()
