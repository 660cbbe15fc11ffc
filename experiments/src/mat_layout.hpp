#pragma once
// The layout of a MATLAB file checked against its bytes before matio reads it. matio 1.5.23
// allocates what a variable's header declares (its dimensions, its struct fields) before it
// knows the data is there: fuzzing found a 174-byte file whose struct declares 6.7 million
// fields (3.6 GB and 11 s in the reading child) and a 280-byte one whose matrix declares 67
// million elements. This walk reads every element's tag and every array's header, inflating
// compressed variables as a stream, and refuses a declared size that the bytes cannot hold.

#include <string>

#include "repmon/experiments/table_input.hpp"

namespace repmon::experiments {

/// Throws InputError naming `source` and the byte where a v5 MAT file (its variables compressed
/// or not) declares more than it holds: an element longer than what contains it, an array
/// whose data element is shorter than its dimensions ask, a struct of more than
/// kMaxTableColumns fields, nesting deeper than kMaxMatNesting. Function handles and opaque
/// objects (MATLAB's string, table, datetime) are checked only to lie inside the file; a v7.3 file
/// (HDF5 inside, read under HDF5's own checks) and a header matio does not take for v5 are left
/// to matio.
void CheckMatLayout(const std::string& source);

}  // namespace repmon::experiments
