# tracer_fit_spec: the fit-spec header both fits share (core/interaction's
# and core/calibration's), above the common helpers, below the fits.
add_library(tracer_fit_spec STATIC fit_spec.cc)
target_link_libraries(tracer_fit_spec PUBLIC tracer_core nlohmann_json::nlohmann_json)
