#include "engine/pddl/parser.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <set>
#include <unordered_map>

#include "engine/common/assets.h"

namespace pushtamp::pddl {

ParseError::ParseError(std::string file, int line, int column, const std::string& message)
    : pushtamp::Error((file.empty() ? std::string("<input>") : file) + ":" + std::to_string(line) + ":" +
                      std::to_string(column) + ": " + message),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

// ast construction helpers
Condition Condition::MakeAtom(std::string predicate, std::vector<std::string> args) {
  Condition c;
  c.kind = Kind::kAtom;
  c.atom = {std::move(predicate), std::move(args), {}};
  return c;
}
Condition Condition::Equals(std::string a, std::string b) {
  Condition c;
  c.kind = Kind::kEquals;
  c.atom = {"=", {std::move(a), std::move(b)}, {}};
  return c;
}
Condition Condition::Not(Condition inner) {
  Condition c;
  c.kind = Kind::kNot;
  c.children.push_back(std::move(inner));
  return c;
}
Condition Condition::And(std::vector<Condition> cs) {
  Condition c;
  c.kind = Kind::kAnd;
  c.children = std::move(cs);
  return c;
}
Condition Condition::Or(std::vector<Condition> cs) {
  Condition c;
  c.kind = Kind::kOr;
  c.children = std::move(cs);
  return c;
}
Condition Condition::Imply(Condition a, Condition b) {
  Condition c;
  c.kind = Kind::kImply;
  c.children.push_back(std::move(a));
  c.children.push_back(std::move(b));
  return c;
}
Condition Condition::Exists(std::vector<TypedName> vars, Condition body) {
  Condition c;
  c.kind = Kind::kExists;
  c.variables = std::move(vars);
  c.children.push_back(std::move(body));
  return c;
}
Condition Condition::Forall(std::vector<TypedName> vars, Condition body) {
  Condition c = Exists(std::move(vars), std::move(body));
  c.kind = Kind::kForall;
  return c;
}
Effect Effect::Add(std::string predicate, std::vector<std::string> args) {
  Effect e;
  e.kind = Kind::kAdd;
  e.atom = {std::move(predicate), std::move(args), {}};
  return e;
}
Effect Effect::Delete(std::string predicate, std::vector<std::string> args) {
  Effect e = Add(std::move(predicate), std::move(args));
  e.kind = Kind::kDelete;
  return e;
}
Effect Effect::And(std::vector<Effect> es) {
  Effect e;
  e.kind = Kind::kAnd;
  e.children = std::move(es);
  return e;
}
Effect Effect::Forall(std::vector<TypedName> vars, Effect inner) {
  Effect e;
  e.kind = Kind::kForall;
  e.variables = std::move(vars);
  e.children.push_back(std::move(inner));
  return e;
}
Effect Effect::When(Condition c, Effect inner) {
  Effect e;
  e.kind = Kind::kWhen;
  e.condition = std::move(c);
  e.children.push_back(std::move(inner));
  return e;
}
Effect Effect::IncreaseCost(double amount) {
  Effect e;
  e.kind = Kind::kIncreaseCost;
  e.cost.is_number = true;
  e.cost.number = amount;
  return e;
}

const PredicateDecl* Domain::FindPredicate(const std::string& name) const {
  for (const auto& p : predicates)
    if (p.name == name) return &p;
  return nullptr;
}
const PredicateDecl* Domain::FindFunction(const std::string& name) const {
  for (const auto& f : functions)
    if (f.name == name) return &f;
  return nullptr;
}

namespace internal {
namespace {

// an s-expression with its source span
struct SExpr {
  bool is_list = false;
  std::string word;
  std::vector<SExpr> items;
  int line = 0, column = 0;          // of the word or the '('
  int end_line = 0, end_column = 0;  // of the closing ')'
};

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool IsWordChar(char c) {
  unsigned char u = static_cast<unsigned char>(c);
  if (std::isalnum(u)) return true;
  return std::string_view("_-?:@.=+*/<>!#$%&^~[]{}|'`,\"\\").find(c) != std::string_view::npos;
}

// tokenise and build the tree; reports unbalanced parentheses and stray characters. a word is a
// run of word characters; '?' only ever starts one, ';' starts a comment anywhere
SExpr ReadTree(const std::string& text, const std::string& file) {
  std::vector<SExpr> stack;
  std::vector<SExpr> top;
  int line = 1, column = 1;
  size_t i = 0;
  auto advance = [&](char c) {
    ++i;
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  };
  while (i < text.size()) {
    char c = text[i];
    if (c == ';') {
      while (i < text.size() && text[i] != '\n') advance(text[i]);
      continue;
    }
    if (std::isspace(static_cast<unsigned char>(c))) {
      advance(c);
      continue;
    }
    if (c == '(') {
      SExpr e;
      e.is_list = true;
      e.line = line;
      e.column = column;
      stack.push_back(std::move(e));
      advance(c);
      continue;
    }
    if (c == ')') {
      if (stack.empty()) throw ParseError(file, line, column, "unexpected ')': no '(' is open here");
      SExpr e = std::move(stack.back());
      stack.pop_back();
      e.end_line = line;
      e.end_column = column;
      advance(c);
      if (stack.empty()) {
        top.push_back(std::move(e));
      } else {
        stack.back().items.push_back(std::move(e));
      }
      continue;
    }
    if (!IsWordChar(c)) {
      std::string shown = std::isprint(static_cast<unsigned char>(c)) ? std::string(1, c) : "\\x" + [&] {
        const char* hex = "0123456789abcdef";
        unsigned char u = static_cast<unsigned char>(c);
        return std::string{hex[u >> 4], hex[u & 15]};
      }();
      throw ParseError(file, line, column, "unexpected character '" + shown + "'");
    }
    SExpr w;
    w.line = line;
    w.column = column;
    size_t start = i;
    // a name ends at '?' (names are letters, digits, '-' and '_'): "aircraft?a" is "aircraft" "?a",
    // as fast downward and val read it; ';' and the parentheses end every word
    advance(text[i]);
    while (i < text.size() && IsWordChar(text[i]) && text[i] != '?') advance(text[i]);
    w.word = Lower(text.substr(start, i - start));
    if (stack.empty()) {
      throw ParseError(file, w.line, w.column, "expected '(' to start a definition, found '" + w.word + "'");
    }
    stack.back().items.push_back(std::move(w));
  }
  if (!stack.empty()) {
    const SExpr& open = stack.back();
    throw ParseError(file, line, column,
                     "unexpected end of file: the '(' opened at " + std::to_string(open.line) + ":" +
                         std::to_string(open.column) + " is never closed (expected ')')");
  }
  if (top.empty()) throw ParseError(file, line, column, "expected '(define ...)', found end of file");
  if (top.size() > 1) {
    throw ParseError(file, top[1].line, top[1].column, "unexpected text after the end of the definition");
  }
  return std::move(top[0]);
}

std::string Describe(const SExpr& e) {
  if (!e.is_list) return "'" + e.word + "'";
  if (e.items.empty()) return "'()'";
  if (!e.items[0].is_list) return "'(" + e.items[0].word + " ...)'";
  return "a nested list '((...'";
}

const std::set<std::string> kSupportedRequirements = {
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions", ":equality",
    ":existential-preconditions", ":universal-preconditions", ":quantified-preconditions",
    ":conditional-effects", ":adl", ":derived-predicates", ":action-costs", ":domain-axioms"};
const std::set<std::string> kUnsupportedRequirements = {
    ":fluents", ":numeric-fluents", ":object-fluents", ":durative-actions", ":duration-inequalities",
    ":continuous-effects", ":timed-initial-literals", ":preferences", ":constraints"};

// a variable or object scope: name -> types
using Scope = std::vector<std::pair<std::string, std::vector<std::string>>>;

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(int line, int column, const std::string& message) const {
    throw ParseError(file_, line, column, message);
  }
  [[noreturn]] void Fail(const SExpr& at, const std::string& message) const { Fail(at.line, at.column, message); }
  [[noreturn]] void Expected(const SExpr& at, const std::string& what) const {
    Fail(at, "expected " + what + ", found " + Describe(at));
  }
  // item i of a list, or an error at the list's ')' naming what was expected
  const SExpr& Item(const SExpr& list, size_t i, const std::string& what) const {
    if (i >= list.items.size()) Fail(list.end_line, list.end_column, "expected " + what + ", found ')'");
    return list.items[i];
  }
  const std::string& Word(const SExpr& e, const std::string& what) const {
    if (e.is_list) Expected(e, what);
    return e.word;
  }
  const SExpr& List(const SExpr& e, const std::string& what) const {
    if (!e.is_list) Expected(e, what);
    return e;
  }
  void Keyword(const SExpr& e, const std::string& keyword) const {
    if (e.is_list || e.word != keyword) Expected(e, "'" + keyword + "'");
  }
  void NoMore(const SExpr& list, size_t count, const std::string& context) const {
    if (list.items.size() > count) {
      Fail(list.items[count], "unexpected " + Describe(list.items[count]) + ": " + context);
    }
  }

  // a name that is not a variable, keyword or number
  std::string PlainName(const SExpr& e, const std::string& what) const {
    const std::string& w = Word(e, what);
    if (w[0] == '?' || w[0] == ':' || w == "-") Expected(e, what);
    return w;
  }

  // typed list of variables (?x ?y - t) or objects (a b - t) in items [from, list.items.size())
  std::vector<TypedName> TypedList(const SExpr& list, size_t from, bool variables, const Domain* domain,
                                   bool declare_types = false, std::vector<const SExpr*>* where = nullptr) const {
    std::vector<TypedName> out;
    size_t pending = 0;
    for (size_t i = from; i < list.items.size(); ++i) {
      const SExpr& e = list.items[i];
      if (!e.is_list && e.word == "-") {
        if (pending == 0) Fail(e, "expected a name before '-'");
        if (i + 1 >= list.items.size()) Fail(list.end_line, list.end_column, "expected a type after '-', found ')'");
        std::vector<std::string> types = TypeSpec(list.items[++i], domain, declare_types);
        for (size_t k = out.size() - pending; k < out.size(); ++k) out[k].types = types;
        pending = 0;
        continue;
      }
      std::string what = variables ? "a variable '?name'" : "a name";
      const std::string& w = Word(e, what);
      if (variables && w[0] != '?') Expected(e, what);
      if (!variables && (w[0] == '?' || w[0] == ':')) Expected(e, what);
      if (variables && w.size() == 1) Fail(e, "expected a variable name after '?'");
      out.push_back({w, {"object"}});
      if (where) where->push_back(&e);
      ++pending;
    }
    return out;
  }

  std::vector<std::string> TypeSpec(const SExpr& e, const Domain* domain, bool declare_types) const {
    std::vector<std::string> types;
    if (e.is_list) {
      Keyword(Item(e, 0, "'either'"), "either");
      if (e.items.size() < 2) Fail(e.end_line, e.end_column, "expected a type name, found ')'");
      for (size_t i = 1; i < e.items.size(); ++i) types.push_back(PlainName(e.items[i], "a type name"));
    } else {
      types.push_back(PlainName(e, "a type name"));
    }
    if (domain && !declare_types) {
      for (size_t k = 0; k < types.size(); ++k) {
        if (!domain->HasType(types[k])) {
          const SExpr& at = e.is_list ? e.items[k + 1] : e;
          Fail(at, "undefined type '" + types[k] + "'");
        }
      }
    }
    return types;
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

// is `type` equal to or below `ancestor`?
bool IsSubtype(const Domain& d, const std::string& type, const std::string& ancestor, int depth = 0) {
  if (type == ancestor || ancestor == "object") return true;
  if (depth > 64) return false;
  auto it = d.types.find(type);
  if (it == d.types.end()) return false;
  for (const auto& p : it->second)
    if (IsSubtype(d, p, ancestor, depth + 1)) return true;
  return false;
}

// can a value of types `have` stand where `want` is required? either-types are unions
bool TypesFit(const Domain& d, const std::vector<std::string>& have, const std::vector<std::string>& want) {
  for (const auto& h : have) {
    bool ok = false;
    for (const auto& w : want) ok = ok || IsSubtype(d, h, w);
    if (!ok) return false;
  }
  return true;
}

std::string TypeText(const std::vector<std::string>& types) {
  if (types.size() == 1) return types[0];
  std::string s = "(either";
  for (const auto& t : types) s += " " + t;
  return s + ")";
}

class BodyReader {
 public:
  BodyReader(const Reader& r, const Domain& d, const Scope& objects) : r_(r), d_(d), objects_(objects) {}

  Condition ParseCondition(const SExpr& e, Scope& scope) const {
    Condition c;
    c.where = {e.line, e.column};
    if (!e.is_list) r_.Expected(e, "a condition '(...)'");
    if (e.items.empty()) return c;  // () is true
    const SExpr& head = e.items[0];
    const std::string& h = r_.Word(head, "a predicate name or 'and', 'or', 'not', 'imply', 'exists', 'forall'");
    if (h == "and" || h == "or") {
      c.kind = h == "and" ? Condition::Kind::kAnd : Condition::Kind::kOr;
      for (size_t i = 1; i < e.items.size(); ++i) c.children.push_back(ParseCondition(e.items[i], scope));
    } else if (h == "not") {
      c.kind = Condition::Kind::kNot;
      c.children.push_back(ParseCondition(r_.Item(e, 1, "a condition after 'not'"), scope));
      r_.NoMore(e, 2, "'not' takes exactly one condition");
    } else if (h == "imply") {
      c.kind = Condition::Kind::kImply;
      c.children.push_back(ParseCondition(r_.Item(e, 1, "the condition of 'imply'"), scope));
      c.children.push_back(ParseCondition(r_.Item(e, 2, "the consequence of 'imply'"), scope));
      r_.NoMore(e, 3, "'imply' takes exactly two conditions");
    } else if (h == "exists" || h == "forall") {
      c.kind = h == "exists" ? Condition::Kind::kExists : Condition::Kind::kForall;
      const SExpr& vars = r_.List(r_.Item(e, 1, "a variable list '(?x - type ...)'"), "a variable list '(?x - type ...)'");
      c.variables = r_.TypedList(vars, 0, true, &d_);
      size_t mark = scope.size();
      for (const auto& v : c.variables) scope.push_back({v.name, v.types});
      c.children.push_back(ParseCondition(r_.Item(e, 2, "the body of '" + h + "'"), scope));
      scope.resize(mark);
      r_.NoMore(e, 3, "'" + h + "' takes a variable list and one condition");
    } else if (h == "=") {
      c.kind = Condition::Kind::kEquals;
      c.atom.predicate = "=";
      c.atom.where = c.where;
      for (size_t i = 1; i < e.items.size(); ++i) {
        c.atom.args.push_back(Term(e.items[i], scope, nullptr));
      }
      if (c.atom.args.size() != 2) {
        r_.Fail(e, "'=' takes 2 arguments, found " + std::to_string(c.atom.args.size()));
      }
    } else if (h == "when" || h == "increase") {
      r_.Fail(head, "'" + h + "' is an effect, expected a condition");
    } else {
      c.kind = Condition::Kind::kAtom;
      c.atom = ParseAtom(e, scope, false);
    }
    return c;
  }

  Atom ParseAtom(const SExpr& e, const Scope& scope, bool in_effect) const {
    Atom a;
    a.where = {e.line, e.column};
    const SExpr& head = r_.Item(e, 0, "a predicate name");
    a.predicate = r_.PlainName(head, "a predicate name");
    const PredicateDecl* decl = d_.FindPredicate(a.predicate);
    if (!decl) r_.Fail(head, "unknown predicate '" + a.predicate + "'");
    size_t arity = e.items.size() - 1;
    if (arity != decl->parameters.size()) {
      r_.Fail(e, "predicate '" + a.predicate + "' takes " + std::to_string(decl->parameters.size()) +
                     " argument" + (decl->parameters.size() == 1 ? "" : "s") + ", found " + std::to_string(arity));
    }
    if (in_effect) {
      for (const auto& dp : d_.derived) {
        if (dp.predicate == a.predicate) r_.Fail(head, "derived predicate '" + a.predicate + "' cannot be an action effect");
      }
    }
    for (size_t i = 1; i < e.items.size(); ++i) {
      a.args.push_back(Term(e.items[i], scope, &decl->parameters[i - 1]));
    }
    return a;
  }

  // a variable in scope or a known object; objects are type-checked against the parameter
  std::string Term(const SExpr& e, const Scope& scope, const TypedName* param) const {
    const std::string& w = r_.Word(e, "a variable or object name");
    if (w[0] == '?') {
      for (auto it = scope.rbegin(); it != scope.rend(); ++it)
        if (it->first == w) return w;
      r_.Fail(e, "undefined variable '" + w + "'");
    }
    for (const auto& o : objects_) {
      if (o.first != w) continue;
      if (param && !TypesFit(d_, o.second, param->types)) {
        r_.Fail(e, "object '" + w + "' has type " + TypeText(o.second) + ", but the parameter needs " +
                       TypeText(param->types));
      }
      return w;
    }
    r_.Fail(e, "unknown object or constant '" + w + "'");
  }

  Effect ParseEffect(const SExpr& e, Scope& scope) const {
    Effect f;
    f.where = {e.line, e.column};
    if (!e.is_list) r_.Expected(e, "an effect '(...)'");
    if (e.items.empty()) return f;  // empty and
    const SExpr& head = e.items[0];
    const std::string& h = r_.Word(head, "a predicate name or 'and', 'not', 'forall', 'when', 'increase'");
    if (h == "and") {
      for (size_t i = 1; i < e.items.size(); ++i) f.children.push_back(ParseEffect(e.items[i], scope));
    } else if (h == "not") {
      f.kind = Effect::Kind::kDelete;
      const SExpr& inner = r_.Item(e, 1, "an atom after 'not'");
      if (!inner.is_list) r_.Expected(inner, "an atom '(predicate ...)'");
      f.atom = ParseAtom(inner, scope, true);
      r_.NoMore(e, 2, "'not' takes exactly one atom");
    } else if (h == "forall") {
      f.kind = Effect::Kind::kForall;
      const SExpr& vars = r_.List(r_.Item(e, 1, "a variable list '(?x - type ...)'"), "a variable list '(?x - type ...)'");
      f.variables = r_.TypedList(vars, 0, true, &d_);
      size_t mark = scope.size();
      for (const auto& v : f.variables) scope.push_back({v.name, v.types});
      f.children.push_back(ParseEffect(r_.Item(e, 2, "the effect of 'forall'"), scope));
      scope.resize(mark);
      r_.NoMore(e, 3, "'forall' takes a variable list and one effect");
    } else if (h == "when") {
      f.kind = Effect::Kind::kWhen;
      f.condition = ParseCondition(r_.Item(e, 1, "the condition of 'when'"), scope);
      f.children.push_back(ParseEffect(r_.Item(e, 2, "the effect of 'when'"), scope));
      r_.NoMore(e, 3, "'when' takes a condition and one effect");
    } else if (h == "increase") {
      f.kind = Effect::Kind::kIncreaseCost;
      const SExpr& target = r_.Item(e, 1, "'(total-cost)'");
      if (!target.is_list || target.items.size() != 1 || target.items[0].is_list || target.items[0].word != "total-cost") {
        r_.Fail(target, "only (increase (total-cost) ...) is supported, found " + Describe(target));
      }
      if (!d_.FindFunction("total-cost")) r_.Fail(target, "function 'total-cost' is not declared in :functions");
      const SExpr& amount = r_.Item(e, 2, "a number or a cost function term");
      if (amount.is_list) {
        f.cost.is_number = false;
        f.cost.function.where = {amount.line, amount.column};
        f.cost.function.predicate = r_.PlainName(r_.Item(amount, 0, "a function name"), "a function name");
        const PredicateDecl* fn = d_.FindFunction(f.cost.function.predicate);
        if (!fn) r_.Fail(amount.items[0], "unknown function '" + f.cost.function.predicate + "'");
        if (amount.items.size() - 1 != fn->parameters.size()) {
          r_.Fail(amount, "function '" + fn->name + "' takes " + std::to_string(fn->parameters.size()) +
                              " arguments, found " + std::to_string(amount.items.size() - 1));
        }
        for (size_t i = 1; i < amount.items.size(); ++i)
          f.cost.function.args.push_back(Term(amount.items[i], scope, nullptr));
      } else {
        f.cost.number = Number(amount);
        if (f.cost.number < 0) r_.Fail(amount, "action costs must not be negative");
      }
      r_.NoMore(e, 3, "'increase' takes a target and an amount");
    } else if (h == "or" || h == "exists" || h == "imply" || h == "=") {
      r_.Fail(head, "'" + h + "' is not allowed in an effect");
    } else {
      f.kind = Effect::Kind::kAdd;
      f.atom = ParseAtom(e, scope, true);
    }
    return f;
  }

  double Number(const SExpr& e) const {
    const std::string& w = r_.Word(e, "a number");
    char* end = nullptr;
    double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0') r_.Expected(e, "a number");
    return v;
  }

 private:
  const Reader& r_;
  const Domain& d_;
  const Scope& objects_;
};

Scope ConstantScope(const Domain& d) {
  Scope s;
  for (const auto& c : d.constants) s.push_back({c.name, c.types});
  return s;
}

void ParseRequirements(const Reader& r, const SExpr& section, std::vector<std::string>& out) {
  for (size_t i = 1; i < section.items.size(); ++i) {
    const SExpr& e = section.items[i];
    const std::string& w = r.Word(e, "a requirement keyword like ':strips'");
    if (kUnsupportedRequirements.count(w)) r.Fail(e, "requirement '" + w + "' is not supported by this planner");
    if (!kSupportedRequirements.count(w)) r.Fail(e, "unknown requirement '" + w + "'");
    out.push_back(w);
  }
}

std::vector<TypedName> ParseParameters(const Reader& r, const SExpr& e, const Domain& d) {
  const SExpr& l = r.List(e, "a parameter list '(?x - type ...)'");
  std::vector<const SExpr*> where;
  auto params = r.TypedList(l, 0, true, &d, false, &where);
  std::set<std::string> seen;
  for (size_t i = 0; i < params.size(); ++i) {
    if (!seen.insert(params[i].name).second) r.Fail(*where[i], "duplicate parameter '" + params[i].name + "'");
  }
  return params;
}

// dependencies of a derived head on derived predicates in its body; strict ones (under negation or
// a universal quantifier) need a lower stratum
struct Dependency {
  std::string from, to;
  bool strict;
  SourceLocation at;
};

void CollectDependencies(const Domain& d, const Condition& c, bool negative, bool universal, const std::string& head,
                         std::vector<Dependency>& out) {
  switch (c.kind) {
    case Condition::Kind::kAtom:
      for (const auto& dp : d.derived)
        if (dp.predicate == c.atom.predicate) {
          out.push_back({c.atom.predicate, head, negative || universal, c.where});
          break;
        }
      return;
    case Condition::Kind::kNot:
      CollectDependencies(d, c.children[0], !negative, universal, head, out);
      return;
    case Condition::Kind::kImply:
      CollectDependencies(d, c.children[0], !negative, universal, head, out);
      CollectDependencies(d, c.children[1], negative, universal, head, out);
      return;
    case Condition::Kind::kExists:
    case Condition::Kind::kForall: {
      bool is_universal = (c.kind == Condition::Kind::kForall) != negative;
      CollectDependencies(d, c.children[0], negative, universal || is_universal, head, out);
      return;
    }
    default:
      for (const auto& ch : c.children) CollectDependencies(d, ch, negative, universal, head, out);
  }
}

void CheckStratified(const Reader& r, const Domain& d) {
  std::vector<Dependency> deps;
  for (const auto& dp : d.derived) CollectDependencies(d, dp.body, false, false, dp.predicate, deps);
  std::map<std::string, int> layer;
  for (const auto& dp : d.derived) layer[dp.predicate] = 0;
  int limit = static_cast<int>(layer.size());
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& dep : deps) {
      int need = layer[dep.from] + (dep.strict ? 1 : 0);
      if (layer[dep.to] >= need) continue;
      layer[dep.to] = need;
      changed = true;
      if (need > limit) {
        r.Fail(dep.at.line, dep.at.column,
               "derived predicate '" + dep.to + "' depends on itself through a negation or forall here: the derived "
               "predicates are not stratified");
      }
    }
  }
}

Domain ReadDomain(const SExpr& root, const std::string& file) {
  Reader r(file);
  Domain d;
  d.file = file;
  if (!root.is_list) r.Expected(root, "'(define ...)'");
  r.Keyword(r.Item(root, 0, "'define'"), "define");
  const SExpr& name = r.List(r.Item(root, 1, "'(domain NAME)'"), "'(domain NAME)'");
  const SExpr& kw = r.Item(name, 0, "'domain'");
  if (!kw.is_list && kw.word == "problem") r.Fail(kw, "expected a domain, found a problem definition");
  r.Keyword(kw, "domain");
  d.name = r.PlainName(r.Item(name, 1, "the domain name"), "the domain name");
  r.NoMore(name, 2, "'(domain NAME)' takes one name");

  // declarations first, so actions may come in any order relative to them
  std::set<std::string> seen;
  std::vector<const SExpr*> bodies;
  for (size_t i = 2; i < root.items.size(); ++i) {
    const SExpr& s = r.List(root.items[i], "a section like '(:predicates ...)'");
    const SExpr& head = r.Item(s, 0, "a section keyword like ':predicates'");
    const std::string& k = r.Word(head, "a section keyword like ':predicates'");
    if (k == ":action" || k == ":derived") {
      bodies.push_back(&s);
      continue;
    }
    if (!seen.insert(k).second) r.Fail(head, "duplicate section '" + k + "'");
    if (k == ":requirements") {
      ParseRequirements(r, s, d.requirements);
    } else if (k == ":types") {
      auto types = r.TypedList(s, 1, false, &d, true);
      for (const auto& t : types) {
        if (t.name == "object" && t.types == std::vector<std::string>{"object"}) continue;
        auto& parents = d.types[t.name];
        for (const auto& p : t.types) {
          if (p == t.name) r.Fail(s, "type '" + t.name + "' cannot be its own parent");
          parents.push_back(p);
        }
      }
      // parents named only as parents are declared too, below object
      std::vector<std::string> implicit;
      for (const auto& [t, parents] : d.types)
        for (const auto& p : parents)
          if (!d.HasType(p)) implicit.push_back(p);
      for (const auto& p : implicit) d.types[p] = {"object"};
    } else if (k == ":constants") {
      std::vector<const SExpr*> where;
      d.constants = r.TypedList(s, 1, false, &d, false, &where);
      std::set<std::string> names;
      for (size_t j = 0; j < d.constants.size(); ++j) {
        if (!names.insert(d.constants[j].name).second) {
          r.Fail(*where[j], "duplicate constant '" + d.constants[j].name + "'");
        }
      }
    } else if (k == ":predicates" || k == ":functions") {
      bool functions = k == ":functions";
      for (size_t j = 1; j < s.items.size(); ++j) {
        const SExpr& p = s.items[j];
        if (functions && !p.is_list && p.word == "-") {
          // "- number" after a function declaration
          const SExpr& t = r.Item(s, ++j, "'number'");
          if (t.is_list || t.word != "number") r.Fail(t, "only numeric functions are supported, found " + Describe(t));
          continue;
        }
        const SExpr& l = r.List(p, functions ? "a function declaration '(name ?x - type ...)'"
                                              : "a predicate declaration '(name ?x - type ...)'");
        PredicateDecl decl;
        decl.where = {l.line, l.column};
        decl.name = r.PlainName(r.Item(l, 0, functions ? "a function name" : "a predicate name"),
                                functions ? "a function name" : "a predicate name");
        if (decl.name == "=" || decl.name == "and" || decl.name == "or" || decl.name == "not") {
          r.Fail(l.items[0], "'" + decl.name + "' is reserved and cannot be declared");
        }
        decl.parameters = r.TypedList(l, 1, true, &d);
        auto& list = functions ? d.functions : d.predicates;
        for (const auto& other : list)
          if (other.name == decl.name) r.Fail(l.items[0], "duplicate declaration of '" + decl.name + "'");
        list.push_back(std::move(decl));
      }
    } else {
      r.Fail(head, "unknown domain section '" + k + "' (expected :requirements, :types, :constants, :predicates, "
                   ":functions, :action or :derived)");
    }
  }

  Scope constants = ConstantScope(d);
  BodyReader br(r, d, constants);
  // derived heads first: effects must know which predicates are derived
  for (const SExpr* sp : bodies) {
    const SExpr& s = *sp;
    if (s.items[0].word != ":derived") continue;
    DerivedPredicate dp;
    dp.where = {s.line, s.column};
    const SExpr& head = r.List(r.Item(s, 1, "the derived predicate '(name ?x - type ...)'"),
                               "the derived predicate '(name ?x - type ...)'");
    dp.predicate = r.PlainName(r.Item(head, 0, "a predicate name"), "a predicate name");
    const PredicateDecl* decl = d.FindPredicate(dp.predicate);
    if (!decl) r.Fail(head.items[0], "derived predicate '" + dp.predicate + "' is not declared in :predicates");
    dp.parameters = r.TypedList(head, 1, true, &d);
    if (dp.parameters.size() != decl->parameters.size()) {
      r.Fail(head, "predicate '" + dp.predicate + "' takes " + std::to_string(decl->parameters.size()) +
                       " arguments, found " + std::to_string(dp.parameters.size()));
    }
    d.derived.push_back(std::move(dp));
  }
  size_t derived_index = 0;
  for (const SExpr* sp : bodies) {
    const SExpr& s = *sp;
    if (s.items[0].word == ":derived") {
      DerivedPredicate& dp = d.derived[derived_index++];
      Scope scope;
      for (const auto& p : dp.parameters) scope.push_back({p.name, p.types});
      dp.body = br.ParseCondition(r.Item(s, 2, "the body of the derived predicate"), scope);
      r.NoMore(s, 3, "':derived' takes a head and one condition");
      continue;
    }
    Action a;
    a.where = {s.line, s.column};
    a.name = r.PlainName(r.Item(s, 1, "the action name"), "the action name");
    for (const auto& other : d.actions)
      if (other.name == a.name) r.Fail(s.items[1], "duplicate action '" + a.name + "'");
    bool have_params = false, have_pre = false, have_eff = false;
    const SExpr* pre = nullptr;
    const SExpr* eff = nullptr;
    for (size_t j = 2; j < s.items.size(); j += 2) {
      const SExpr& key = s.items[j];
      const std::string& k = r.Word(key, "':parameters', ':precondition' or ':effect'");
      const SExpr& value = r.Item(s, j + 1, "a value for '" + k + "'");
      bool* flag = k == ":parameters" ? &have_params : k == ":precondition" ? &have_pre : k == ":effect" ? &have_eff : nullptr;
      if (!flag) r.Expected(key, "':parameters', ':precondition' or ':effect'");
      if (*flag) r.Fail(key, "duplicate '" + k + "' in action '" + a.name + "'");
      *flag = true;
      if (k == ":parameters") a.parameters = ParseParameters(r, value, d);
      if (k == ":precondition") pre = &value;
      if (k == ":effect") eff = &value;
    }
    Scope scope;
    for (const auto& p : a.parameters) scope.push_back({p.name, p.types});
    if (pre) a.precondition = br.ParseCondition(*pre, scope);
    if (eff) a.effect = br.ParseEffect(*eff, scope);
    d.actions.push_back(std::move(a));
  }
  CheckStratified(r, d);
  return d;
}

Problem ReadProblem(const SExpr& root, const Domain& d, const std::string& file) {
  Reader r(file);
  Problem p;
  p.file = file;
  if (!root.is_list) r.Expected(root, "'(define ...)'");
  r.Keyword(r.Item(root, 0, "'define'"), "define");
  const SExpr& name = r.List(r.Item(root, 1, "'(problem NAME)'"), "'(problem NAME)'");
  const SExpr& kw = r.Item(name, 0, "'problem'");
  if (!kw.is_list && kw.word == "domain") r.Fail(kw, "expected a problem, found a domain definition");
  r.Keyword(kw, "problem");
  p.name = r.PlainName(r.Item(name, 1, "the problem name"), "the problem name");
  r.NoMore(name, 2, "'(problem NAME)' takes one name");

  Scope objects = ConstantScope(d);
  std::set<std::string> seen;
  const SExpr* goal = nullptr;
  const SExpr* init = nullptr;
  bool have_domain = false;
  for (size_t i = 2; i < root.items.size(); ++i) {
    const SExpr& s = r.List(root.items[i], "a section like '(:init ...)'");
    const SExpr& head = r.Item(s, 0, "a section keyword like ':init'");
    const std::string& k = r.Word(head, "a section keyword like ':init'");
    if (!seen.insert(k).second) r.Fail(head, "duplicate section '" + k + "'");
    if (k == ":domain") {
      const SExpr& dn = r.Item(s, 1, "the domain name");
      p.domain_name = r.PlainName(dn, "the domain name");
      if (p.domain_name != d.name) {
        r.Fail(dn, "problem is for domain '" + p.domain_name + "', but the domain is '" + d.name + "'");
      }
      r.NoMore(s, 2, "':domain' takes one name");
      have_domain = true;
    } else if (k == ":requirements") {
      std::vector<std::string> reqs;
      ParseRequirements(r, s, reqs);
    } else if (k == ":objects") {
      std::vector<const SExpr*> where;
      auto objs = r.TypedList(s, 1, false, &d, false, &where);
      for (size_t j = 0; j < objs.size(); ++j) {
        bool dup = false;
        for (const auto& o : objects) dup = dup || o.first == objs[j].name;
        bool is_constant = false;
        for (const auto& c : d.constants) is_constant = is_constant || c.name == objs[j].name;
        if (dup && !is_constant) r.Fail(*where[j], "duplicate object '" + objs[j].name + "'");
        if (dup) continue;  // re-declared domain constant
        objects.push_back({objs[j].name, objs[j].types});
        p.objects.push_back(objs[j]);
      }
    } else if (k == ":init") {
      init = &s;
    } else if (k == ":goal") {
      goal = &s;
    } else if (k == ":metric") {
      const SExpr& dir = r.Item(s, 1, "'minimize'");
      r.Keyword(dir, "minimize");
      const SExpr& what = r.Item(s, 2, "'(total-cost)'");
      if (!what.is_list || what.items.size() != 1 || what.items[0].is_list || what.items[0].word != "total-cost") {
        r.Fail(what, "only ':metric minimize (total-cost)' is supported, found " + Describe(what));
      }
      p.minimize_total_cost = true;
    } else {
      r.Fail(head, "unknown problem section '" + k + "' (expected :domain, :requirements, :objects, :init, :goal or :metric)");
    }
  }
  if (!have_domain) r.Fail(root.end_line, root.end_column, "expected a '(:domain NAME)' section, found ')'");
  if (!goal) r.Fail(root.end_line, root.end_column, "expected a '(:goal ...)' section, found ')'");

  BodyReader br(r, d, objects);
  if (init) {
    Scope none;
    for (size_t j = 1; j < init->items.size(); ++j) {
      const SExpr& e = init->items[j];
      if (!e.is_list || e.items.empty()) r.Expected(e, "an initial atom '(predicate object ...)'");
      const std::string& h = r.Word(e.items[0], "a predicate name");
      if (h == "not") r.Fail(e, "negative literals are not allowed in :init (anything not listed is false)");
      if (h == "=") {
        NumericFact nf;
        const SExpr& fe = r.List(r.Item(e, 1, "a function term '(f object ...)'"), "a function term '(f object ...)'");
        nf.function.where = {fe.line, fe.column};
        nf.function.predicate = r.PlainName(r.Item(fe, 0, "a function name"), "a function name");
        const PredicateDecl* fn = d.FindFunction(nf.function.predicate);
        if (!fn) r.Fail(fe.items[0], "unknown function '" + nf.function.predicate + "'");
        if (fe.items.size() - 1 != fn->parameters.size()) {
          r.Fail(fe, "function '" + fn->name + "' takes " + std::to_string(fn->parameters.size()) +
                         " arguments, found " + std::to_string(fe.items.size() - 1));
        }
        for (size_t a = 1; a < fe.items.size(); ++a) {
          if (!fe.items[a].is_list && fe.items[a].word[0] == '?') r.Fail(fe.items[a], "variables are not allowed in :init");
          nf.function.args.push_back(br.Term(fe.items[a], none, &fn->parameters[a - 1]));
        }
        nf.value = br.Number(r.Item(e, 2, "a number"));
        r.NoMore(e, 3, "'=' takes a function term and a number");
        p.numeric_init.push_back(std::move(nf));
        continue;
      }
      for (size_t a = 1; a < e.items.size(); ++a) {
        if (!e.items[a].is_list && e.items[a].word[0] == '?') r.Fail(e.items[a], "variables are not allowed in :init");
      }
      Atom atom = br.ParseAtom(e, none, false);
      for (const auto& dp : d.derived) {
        if (dp.predicate == atom.predicate) r.Fail(e, "derived predicate '" + atom.predicate + "' cannot appear in :init");
      }
      p.init.push_back(std::move(atom));
    }
  }
  Scope scope;
  p.goal = br.ParseCondition(r.Item(*goal, 1, "a goal condition"), scope);
  r.NoMore(*goal, 2, "':goal' takes one condition");
  return p;
}

}  // namespace
}  // namespace internal

Domain ParseDomain(const std::string& text, const std::string& file) {
  return internal::ReadDomain(internal::ReadTree(text, file), file);
}

Domain ParseDomainFile(const std::filesystem::path& path) { return ParseDomain(ReadTextFile(path), path.string()); }

Problem ParseProblem(const std::string& text, const Domain& domain, const std::string& file) {
  return internal::ReadProblem(internal::ReadTree(text, file), domain, file);
}

Problem ParseProblemFile(const std::filesystem::path& path, const Domain& domain) {
  return ParseProblem(ReadTextFile(path), domain, path.string());
}

namespace {

void CheckAtom(const Domain& d, const std::unordered_map<std::string, std::vector<std::string>>& objects,
               const std::vector<std::string>& vars, const Atom& a, const std::string& where) {
  auto text = [&] {
    std::string s = "(" + a.predicate;
    for (const auto& x : a.args) s += " " + x;
    return s + ")";
  };
  const PredicateDecl* decl = a.predicate == "=" ? nullptr : d.FindPredicate(a.predicate);
  if (a.predicate != "=" && !decl) throw Error(where + ": unknown predicate in " + text());
  size_t arity = decl ? decl->parameters.size() : 2;
  if (a.args.size() != arity) {
    throw Error(where + ": " + text() + " has " + std::to_string(a.args.size()) + " arguments, expected " +
                std::to_string(arity));
  }
  for (size_t i = 0; i < a.args.size(); ++i) {
    const std::string& x = a.args[i];
    if (!x.empty() && x[0] == '?') {
      if (std::find(vars.begin(), vars.end(), x) == vars.end()) {
        throw Error(where + ": undefined variable " + x + " in " + text());
      }
      continue;
    }
    auto it = objects.find(x);
    if (it == objects.end()) throw Error(where + ": unknown object '" + x + "' in " + text());
    if (decl && !internal::TypesFit(d, it->second, decl->parameters[i].types)) {
      throw Error(where + ": object '" + x + "' has the wrong type for " + text());
    }
  }
}

void CheckCondition(const Domain& d, const std::unordered_map<std::string, std::vector<std::string>>& objects,
                    std::vector<std::string>& vars, const Condition& c, const std::string& where) {
  switch (c.kind) {
    case Condition::Kind::kTrue:
      return;
    case Condition::Kind::kAtom:
    case Condition::Kind::kEquals:
      CheckAtom(d, objects, vars, c.atom, where);
      return;
    case Condition::Kind::kExists:
    case Condition::Kind::kForall: {
      size_t mark = vars.size();
      for (const auto& v : c.variables) {
        for (const auto& t : v.types)
          if (!d.HasType(t)) throw Error(where + ": undefined type '" + t + "'");
        vars.push_back(v.name);
      }
      for (const auto& ch : c.children) CheckCondition(d, objects, vars, ch, where);
      vars.resize(mark);
      return;
    }
    default:
      for (const auto& ch : c.children) CheckCondition(d, objects, vars, ch, where);
  }
}

}  // namespace

void CheckProblem(const Domain& domain, const Problem& problem) {
  std::string where = "problem '" + problem.name + "'";
  std::unordered_map<std::string, std::vector<std::string>> objects;
  for (const auto& c : domain.constants) objects[c.name] = c.types;
  for (const auto& o : problem.objects) {
    for (const auto& t : o.types)
      if (!domain.HasType(t)) throw Error(where + ": object '" + o.name + "' has undefined type '" + t + "'");
    auto [it, fresh] = objects.emplace(o.name, o.types);
    if (!fresh && it->second != o.types) throw Error(where + ": duplicate object '" + o.name + "'");
  }
  std::vector<std::string> vars;
  for (const auto& a : problem.init) {
    CheckAtom(domain, objects, vars, a, where + " :init");
    for (const auto& dp : domain.derived)
      if (dp.predicate == a.predicate) throw Error(where + ": derived predicate '" + a.predicate + "' in :init");
  }
  CheckCondition(domain, objects, vars, problem.goal, where + " :goal");
}

}  // namespace pushtamp::pddl
