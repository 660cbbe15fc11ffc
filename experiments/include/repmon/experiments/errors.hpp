#pragma once
// The error a user sees for bad input: one line naming the file and the place.

#include <stdexcept>
#include <string>

namespace repmon::experiments {

/// Bad user input (config, data file, flag). The `repmon` program prints what() on one line and
/// exits with code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run stopped by SIGINT or SIGTERM (see interrupt.hpp); finished work has been kept.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace repmon::experiments
