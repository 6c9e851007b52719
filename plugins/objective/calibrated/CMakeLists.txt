tracer_add_plugin(NAME calibrated SOURCES calibrated.cc LIBS tracer_calibration)
