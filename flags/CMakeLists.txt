# The one flag parser of the binaries: declared flags, parsing and generated --help.
add_library(semap_flags STATIC flag_set.cc)
target_include_directories(semap_flags PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semap_flags PUBLIC absl::status absl::statusor absl::strings)
semap_warnings(semap_flags)
