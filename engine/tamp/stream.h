#pragma once

// pddlstream stream files and the c++ generators they are bound to by name.
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/pddl/ast.h"

namespace pushtamp::tamp {

// (:stream NAME :inputs (...) :domain (...) :outputs (...) :certified (...)), or
// (:function (NAME ?x ...) domain): a cost term, kept with is_function set
struct StreamDecl {
  std::string name;
  std::vector<std::string> inputs, outputs;  // variables with their '?'
  std::vector<pddl::Atom> domain, certified;
  bool is_function = false;
  pddl::SourceLocation where;
  bool is_test() const { return outputs.empty() && !is_function; }
};

struct StreamFile {
  std::string name;
  std::string file;
  std::vector<StreamDecl> streams;
  std::vector<StreamDecl> functions;
};

// parse a stream file; errors are pddl::ParseError "file:line:column: ..."
StreamFile ParseStreams(const std::string& text, const std::string& file = "<stream>");
StreamFile ParseStreamFile(const std::filesystem::path& path);
// every predicate a stream uses must be declared in the domain with its arity; every domain
// variable an input, every certified variable an input or output. throws naming file:line.
void CheckStreams(const StreamFile& streams, const pddl::Domain& domain);

// a value a stream consumes or produces; one struct for every kind keeps the solver generic
struct Value {
  enum class Kind { kBlock, kRegion, kPose, kGrasp, kConf, kTraj };
  Kind kind = Kind::kBlock;
  std::string name;                                      // block or region name
  int block = -1;                                        // kBlock: index into the scene's blocks
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();   // kPose: X_WB; kGrasp: X_TB (block in tool)
  double finger_m = 0.0;                                 // kGrasp: each finger's opening
  // kGrasp: where a pick slides the cube along the floor before lifting it (in the cube's frame,
  // zero for none): a cube pressed against a neighbour drags it up when lifted straight
  Eigen::Vector2d peel_B_m = Eigen::Vector2d::Zero();
  Eigen::VectorXd q;                                     // kConf: full configuration
  std::vector<Eigen::VectorXd> path;                     // kTraj: full configurations
  // kTraj (a pick's approach with a peeling grasp): the way up from the grasp, the slide then the
  // line to path.front(); empty: the approach reversed
  std::vector<Eigen::VectorXd> lift;
  std::string held;                                      // kTraj: the block held along it ("" = none)
  // kTraj: world aabbs (min, max) swept by the robot (and held block), filled on first use
  mutable std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> swept;
};
using ValuePtr = std::shared_ptr<const Value>;

// one stream instance's generator: each Next() returns zero or more output tuples; a finite one
// says when it is exhausted. a test returns one empty tuple when it holds.
class Generator {
 public:
  virtual ~Generator() = default;
  virtual std::vector<std::vector<ValuePtr>> Next() = 0;
  virtual bool exhausted() const = 0;
  // the next call is a costly fallback after a cheap try gave nothing: the adaptive planner
  // leaves the instance out until it finds no plan without it
  virtual bool deferred() const { return false; }
};

// what a stream name is bound to
struct StreamImpl {
  std::function<std::unique_ptr<Generator>(const std::vector<ValuePtr>& inputs)> make;
  int cost_class = 1;  // order within a stream plan: 0 tests, 1 samplers, 2 ik, 3 motion planning
  // the work of one call in the solver's deterministic units (StreamSolver: sampling is weighed
  // against search by work, not by time); < 0: by cost class (tests and samplers 1, ik and motions 100)
  double work = -1.0;
};
using StreamRegistry = std::map<std::string, StreamImpl>;

// a generator from a function called once (finite, exhausted after its first call)
std::unique_ptr<Generator> OnceGenerator(std::function<std::vector<std::vector<ValuePtr>>()> fn);
// a generator over a list computed up front, one tuple per Next()
std::unique_ptr<Generator> ListGenerator(std::vector<std::vector<ValuePtr>> items, int per_call = 1);
// a cheap try first; where it gives nothing, a second call runs the costly one (deferred until
// then); exhausted after the try that gave something, or after both
std::unique_ptr<Generator> FallbackGenerator(std::function<std::vector<std::vector<ValuePtr>>()> cheap,
                                             std::function<std::vector<std::vector<ValuePtr>>()> costly);
// a test: one empty tuple when fn() holds, nothing otherwise; exhausted after one call
std::unique_ptr<Generator> TestGenerator(std::function<bool()> fn);

// every stream of the file must have an implementation; throws naming the file, line and name
void CheckBindings(const StreamFile& streams, const StreamRegistry& registry);

}  // namespace pushtamp::tamp
