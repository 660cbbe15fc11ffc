#pragma once
// What the libFuzzer targets share: bad input must end in repmon::InputError (the program's
// exit 2); anything else escaping is a finding, so it aborts and libFuzzer reports it.

#include <cstdlib>
#include <exception>
#include <iostream>

#include "repmon/error.hpp"

namespace repmon::fuzz {

template <typename F>
void ExpectOnlyInputErrors(F&& f) {
  try {
    f();
  } catch (const repmon::InputError&) {
    // The answer to bad input.
  } catch (const std::exception& e) {
    std::cerr << "fuzz: unexpected exception: " << e.what() << std::endl;
    std::abort();
  }
}

}  // namespace repmon::fuzz
