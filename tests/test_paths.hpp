// Where the tests find the source tree and the programs they run. The values are defined in
// test_paths.cpp, which tests/CMakeLists.txt generates in the build folder: only that small file
// holds a clone's absolute paths, so a new clone misses ccache for it and for no test source.
#pragma once

namespace repmon::testing {

extern const char kSourceDir[];
extern const char kRepmonVersion[];
extern const char kRepmonExe[];
extern const char kMpiExec[];

}  // namespace repmon::testing
