#pragma once

// the lifted pddl model: what the parser produces and what a tamp solver may build in memory.
// every name is lowercase (pddl is case-insensitive); variables keep their leading '?'.
#include <map>
#include <string>
#include <vector>

namespace pushtamp::pddl {

// where a construct came from, for error messages; line 0 means "built in memory"
struct SourceLocation {
  int line = 0;
  int column = 0;
};

// "?x - block", or an object "b1 - block"; several types mean (either t1 t2)
struct TypedName {
  std::string name;
  std::vector<std::string> types{"object"};
};

// (pred arg...) where each arg is a variable "?x" or an object/constant name
struct Atom {
  std::string predicate;
  std::vector<std::string> args;
  SourceLocation where;
};

struct Condition {
  enum class Kind { kTrue, kAtom, kEquals, kNot, kAnd, kOr, kImply, kExists, kForall };
  Kind kind = Kind::kTrue;
  Atom atom;                        // kAtom; kEquals uses atom.args[0..1]
  std::vector<Condition> children;  // kNot: 1, kImply: 2 (if, then), kAnd/kOr: any, quantifiers: 1
  std::vector<TypedName> variables; // kExists / kForall
  SourceLocation where;

  static Condition True() { return {}; }
  static Condition MakeAtom(std::string predicate, std::vector<std::string> args);
  static Condition Equals(std::string a, std::string b);
  static Condition Not(Condition c);
  static Condition And(std::vector<Condition> cs);
  static Condition Or(std::vector<Condition> cs);
  static Condition Imply(Condition a, Condition b);
  static Condition Exists(std::vector<TypedName> vars, Condition body);
  static Condition Forall(std::vector<TypedName> vars, Condition body);
};

// (increase (total-cost) N) or (increase (total-cost) (f args))
struct CostExpression {
  bool is_number = true;
  double number = 0;
  Atom function;  // when !is_number
};

struct Effect {
  enum class Kind { kAnd, kAdd, kDelete, kForall, kWhen, kIncreaseCost };
  Kind kind = Kind::kAnd;
  Atom atom;                         // kAdd / kDelete
  std::vector<Effect> children;      // kAnd: any, kForall / kWhen: 1
  std::vector<TypedName> variables;  // kForall
  Condition condition;               // kWhen
  CostExpression cost;               // kIncreaseCost
  SourceLocation where;

  static Effect Add(std::string predicate, std::vector<std::string> args);
  static Effect Delete(std::string predicate, std::vector<std::string> args);
  static Effect And(std::vector<Effect> es);
  static Effect Forall(std::vector<TypedName> vars, Effect e);
  static Effect When(Condition c, Effect e);
  static Effect IncreaseCost(double amount);
};

struct PredicateDecl {
  std::string name;
  std::vector<TypedName> parameters;
  SourceLocation where;
};

struct Action {
  std::string name;
  std::vector<TypedName> parameters;
  Condition precondition;
  Effect effect;
  SourceLocation where;
};

// (:derived (head ?x - t ...) body)
struct DerivedPredicate {
  std::string predicate;
  std::vector<TypedName> parameters;
  Condition body;
  SourceLocation where;
};

struct Domain {
  std::string name;
  std::string file;  // for messages; empty when built in memory
  std::vector<std::string> requirements;
  std::map<std::string, std::vector<std::string>> types;  // type -> parents ("object" has none)
  std::vector<TypedName> constants;
  std::vector<PredicateDecl> predicates;
  std::vector<PredicateDecl> functions;  // only (total-cost) and static cost functions
  std::vector<Action> actions;
  std::vector<DerivedPredicate> derived;

  const PredicateDecl* FindPredicate(const std::string& name) const;
  const PredicateDecl* FindFunction(const std::string& name) const;
  bool HasType(const std::string& type) const { return type == "object" || types.count(type) > 0; }
};

// (= (f args) value) in :init
struct NumericFact {
  Atom function;
  double value = 0;
};

struct Problem {
  std::string name;
  std::string domain_name;
  std::string file;
  std::vector<TypedName> objects;
  std::vector<Atom> init;
  std::vector<NumericFact> numeric_init;
  Condition goal;
  bool minimize_total_cost = false;

  // helpers for building problems in memory
  void AddObject(const std::string& name, const std::string& type = "object") {
    objects.push_back({name, {type}});
  }
  void AddInit(const std::string& predicate, std::vector<std::string> args) {
    init.push_back({predicate, std::move(args), {}});
  }
};

}  // namespace pushtamp::pddl
