repmon_add_module(sim
  SOURCES
    src/friction.cpp
    src/model.cpp
    src/arm_dynamics.cpp
    src/plant.cpp
    src/task.cpp
    src/controller.cpp
    src/disturbances.cpp
    src/cvode_integrator.cpp
    src/integrator_options.cpp
    src/fixed_step.cpp
    src/plant_kernel.cpp
    src/propagators.cpp
    src/simulator.cpp
    src/execution_loop.cpp
    src/fixed_step_lanes.cpp
    src/reference_samples.cpp
    src/wear_profile.cpp
    src/temperature_profile.cpp
  PUBLIC_LIBS repmon::core Eigen3::Eigen
  PRIVATE_LIBS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
               SUNDIALS::sunlinsoldense)
