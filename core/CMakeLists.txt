# repmon::core: what every module shares: the error family (repmon/error.hpp) and the seeded
# random streams (repmon/random.hpp) that the simulator and the threshold designs draw from.
repmon_add_module(core SOURCES src/random.cpp)
