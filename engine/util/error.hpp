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

// A command line that is wrong by itself (an option's value malformed or out of its
// range), found before any file is read: exit status 2, as the parser's own errors.
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace wt
