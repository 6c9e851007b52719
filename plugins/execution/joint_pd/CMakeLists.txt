tracer_add_plugin(NAME joint_pd SOURCES joint_pd.cc LIBS tracer::model)
