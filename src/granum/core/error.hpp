// Error types. Input errors carry where the bad value came from, so that the user can fix the
// case file without reading code; blow-ups carry the physical diagnosis.
#pragma once
#include <stdexcept>
#include <string>

namespace granum {

// A value a user gave is wrong. The message names the file, line, column, key and value and says
// what is expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The integration became unphysical (NaN, overlap beyond the limit, runaway speed).
class BlowUpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A checkpoint or other binary file is corrupt, truncated or of another version.
class FileFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace granum
