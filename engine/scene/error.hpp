#pragma once
#include <stdexcept>
#include <string>

namespace wt {

// A refused input or a failed run: the message names the file, line or option.
// The command line turns it into exit status 1.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wt
