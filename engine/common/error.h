#pragma once

#include <stdexcept>
#include <string>

namespace pushtamp {

// an error a user can act on: it names the file, line or field at fault.
// every engine module throws this (or a subclass) for bad input.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// "file: message", or "file:line: message" when the line is known (line >= 1)
Error FileError(const std::string& file, const std::string& message, int line = 0);

// "file: field 'blocks[2].pose': message"
Error FieldError(const std::string& file, const std::string& field, const std::string& message);

}  // namespace pushtamp
