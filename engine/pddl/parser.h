#pragma once

// pddl domain and problem parser. errors are ParseError with "file:line:column: expected ..., found ...".
#include <filesystem>
#include <string>

#include "engine/common/error.h"
#include "engine/pddl/ast.h"

namespace pushtamp::pddl {

class ParseError : public pushtamp::Error {
 public:
  ParseError(std::string file, int line, int column, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_;
  int column_;
};

// parse a domain from text; `file` names the source in messages
Domain ParseDomain(const std::string& text, const std::string& file = "<domain>");
Domain ParseDomainFile(const std::filesystem::path& path);

// parse a problem for `domain`; objects, predicates and types are checked against it
Problem ParseProblem(const std::string& text, const Domain& domain, const std::string& file = "<problem>");
Problem ParseProblemFile(const std::filesystem::path& path, const Domain& domain);

// check a problem built in memory against its domain (unknown names, arity, types);
// throws pushtamp::Error naming the offending atom. the parser runs the same checks with locations.
void CheckProblem(const Domain& domain, const Problem& problem);

}  // namespace pushtamp::pddl
