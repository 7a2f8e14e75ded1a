# model/io: strict JSON and CSV readers, atomic file writes, and the vehicle file loader. Kept
# apart from yawlab_model so the model itself needs no JSON library.
# fmt's implementation, once (fmt_implementation.cc); its headers come with the target.
add_library(yawlab_fmt fmt_implementation.cc)
yawlab_library_includes(yawlab_fmt)
target_include_directories(yawlab_fmt PUBLIC
                           $<BUILD_INTERFACE:$<TARGET_PROPERTY:fmt::fmt,INTERFACE_INCLUDE_DIRECTORIES>>)

add_library(yawlab_model_io
  atomic_file.cc
  csv.cc
  csv_cells.cc
  json_reader.cc
  table.cc
  read_file.cc
  vehicle_io.cc
)
yawlab_library_includes(yawlab_model_io)
target_link_libraries(yawlab_model_io PUBLIC yawlab_model nlohmann_json::nlohmann_json)
yawlab_warnings(yawlab_model_io)
yawlab_uses_fmt(yawlab_model_io)
