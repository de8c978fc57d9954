#include "engine/common/error.h"

namespace pushtamp {

Error FileError(const std::string& file, const std::string& message, int line) {
  std::string where;
  where.append(file.empty() ? "<input>" : file.c_str());
  if (line >= 1) where.append(":").append(std::to_string(line));
  where.append(": ").append(message);
  return Error(where);
}

Error FieldError(const std::string& file, const std::string& field, const std::string& message) {
  return FileError(file, "field '" + field + "': " + message);
}

}  // namespace pushtamp
