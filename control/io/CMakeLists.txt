# control/io: controller files (load, save, the numeric field list the tuner uses).
add_library(yawlab_control_io
  controller_io.cc
)
yawlab_library_includes(yawlab_control_io)
target_link_libraries(yawlab_control_io PUBLIC yawlab_control yawlab_model_io
                                               nlohmann_json::nlohmann_json)
yawlab_warnings(yawlab_control_io)
