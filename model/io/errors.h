// The error every loader throws for bad input: a file that is missing, malformed, has an unknown or
// missing key, a value of the wrong type or out of range, a bad CSV row. Its what() is the complete
// message a user sees, and it always names the file and the key path (or the CSV line) and says
// what was expected and what was found, e.g.
//   data/scenarios/x.json: key 'steering.amplitude_sw_deg': expected a number in [-720, 720] deg,
//   got "abc"
// The command line maps it to exit code 2 (bad input), apart from internal errors.
#pragma once

#include <stdexcept>
#include <string>

namespace yawlab {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace yawlab
