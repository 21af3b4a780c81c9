# hevcal_core: the numerical library. It links nothing but the C++ standard library (and
# the thread library for its parallel sweeps); it knows nothing of HTTP or SQL. The list is
# explicit: a new file goes here.
add_library(hevcal_core STATIC
  adaptive_ecms.cc baseline_schedule.cc battery.cc comparison.cc composite_cycle.cc dp.cc dp_schedule.cc
  drive_cycle.cc driveability.cc engine.cc limits.cc measured_run.cc metrics.cc modal_cycles.cc motor.cc
  parallel.cc powertrain_step.cc run_comparison.cc schedule_edit.cc schedule_generator.cc shift_schedule.cc simulator.cc
  status.cc sweep.cc synthetic_maps.cc table.cc torque_split.cc validation.cc vehicle.cc)
target_include_directories(hevcal_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hevcal_core PUBLIC Threads::Threads)
