// normalisation and grounding: ast -> nnf -> forall compiled to axioms -> dnf -> rules,
// then a semi-naive relaxed-reachability fixpoint that instantiates rules by joining their
// positive atoms against the reachable atoms, and finally the propositional task.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "engine/common/error.h"
#include "engine/pddl/parser.h"
#include "engine/pddl/task.h"

namespace pushtamp::pddl {

int Task::FindFact(const std::string& name) const {
  auto it = fact_index_.find(name);
  return it == fact_index_.end() ? -1 : it->second;
}

std::vector<int> Task::FindOperators(const std::string& name) const {
  std::vector<int> out;
  auto [b, e] = op_index_.equal_range(name);
  for (auto it = b; it != e; ++it) out.push_back(it->second);
  std::sort(out.begin(), out.end());
  return out;
}

void Task::BuildIndex() {
  fact_index_.clear();
  op_index_.clear();
  for (size_t i = 0; i < facts.size(); ++i) fact_index_[facts[i].name] = static_cast<int>(i);
  for (size_t i = 0; i < operators.size(); ++i) op_index_.emplace(operators[i].name, static_cast<int>(i));
}

namespace internal {
namespace {

struct VecHash {
  size_t operator()(const std::vector<int>& v) const {
    uint64_t h = 1469598103934665603ull;
    for (int x : v) {
      h ^= static_cast<uint64_t>(static_cast<uint32_t>(x));
      h *= 1099511628211ull;
      h ^= h >> 29;
    }
    return static_cast<size_t>(h);
  }
};

struct Arg {
  bool is_var = false;
  int id = 0;  // variable id in the scope, or object id
};

constexpr int kEquality = -1;

struct Lit {
  int pred = 0;  // kEquality for (= a b)
  bool neg = false;
  std::vector<Arg> args;
};

enum class FK { kTrue, kFalse, kLit, kAnd, kOr, kExists, kForall };

struct F {
  FK kind = FK::kTrue;
  Lit lit;
  std::vector<F> ch;
  std::vector<int> vars;
};

struct Conj {
  std::vector<int> vars;  // existential variables, free in the conjunction
  std::vector<Lit> lits;
};

struct Pred {
  std::string name;
  int arity = 0;
  bool derived = false;
  bool fluent = false;  // appears in an effect
};

struct Var {
  std::string name;
  int domain = 0;  // index into Grounder::domains_
};

// an instantiable rule: an action variant or an axiom rule
struct Rule {
  int scope = 0;
  std::vector<int> vars;  // every variable the rule binds
  std::vector<Lit> pos;   // positive atoms, joined against reachable atoms
  std::vector<Lit> other; // negative literals and equalities
  int action = -1;        // action rules
  int head_pred = -1;     // axiom rules
  std::vector<Arg> head_args;
};

struct GEffect {
  std::vector<int> vars;  // forall and existential variables of the condition
  std::vector<Lit> cond;
  Lit atom;
  bool add = true;
};

struct CostTerm {
  bool is_number = true;
  double number = 0;
  std::string function;
  std::vector<Arg> args;
};

struct LAction {
  std::string name;
  int scope = 0;
  std::vector<int> params;
  std::vector<GEffect> effects;
  std::vector<CostTerm> cost;
};

struct LAxiom {
  int scope = 0;
  int head_pred = 0;
  std::vector<int> head_vars;
  F body;
};

class Grounder {
 public:
  Grounder(const Domain& d, const Problem& p, const GroundingOptions& o) : d_(d), p_(p), opt_(o) {}

  Task Run() {
    auto t0 = std::chrono::steady_clock::now();
    CheckProblem(d_, p_);
    SetupObjectsAndTypes();
    SetupPredicates();
    NormaliseActions();
    NormaliseAxioms();
    NormaliseGoal();
    ProcessPendingAxioms();
    Reach();
    Task task = Build();
    task.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return task;
  }

 private:
  // ---------- objects, types, predicates ----------
  void SetupObjectsAndTypes() {
    for (const auto& c : d_.constants) AddObject(c.name, c.types);
    for (const auto& o : p_.objects) AddObject(o.name, o.types);
  }
  void AddObject(const std::string& name, const std::vector<std::string>& types) {
    if (object_ids_.count(name)) return;
    object_ids_[name] = static_cast<int>(objects_.size());
    objects_.push_back(name);
    object_types_.push_back(types);
  }
  bool IsA(const std::string& type, const std::string& ancestor, int depth = 0) const {
    if (type == ancestor || ancestor == "object") return true;
    if (depth > 64) return false;
    auto it = d_.types.find(type);
    if (it == d_.types.end()) return false;
    for (const auto& p : it->second)
      if (IsA(p, ancestor, depth + 1)) return true;
    return false;
  }
  int DomainOf(const std::vector<std::string>& types) {
    std::vector<std::string> key = types;
    std::sort(key.begin(), key.end());
    auto it = domain_ids_.find(key);
    if (it != domain_ids_.end()) return it->second;
    int id = static_cast<int>(domains_.size());
    domain_ids_[key] = id;
    std::vector<int> objs;
    std::vector<char> member(objects_.size(), 0);
    for (size_t o = 0; o < objects_.size(); ++o) {
      bool in = true;  // an object of (either a b) type belongs where each of a, b fits
      for (const auto& ot : object_types_[o]) {
        bool fits = false;
        for (const auto& t : types) fits = fits || IsA(ot, t);
        in = in && fits;
      }
      if (in) {
        objs.push_back(static_cast<int>(o));
        member[o] = 1;
      }
    }
    domains_.push_back(std::move(objs));
    domain_member_.push_back(std::move(member));
    return id;
  }

  void SetupPredicates() {
    for (const auto& p : d_.predicates) {
      pred_ids_[p.name] = static_cast<int>(preds_.size());
      preds_.push_back({p.name, static_cast<int>(p.parameters.size()), false, false});
    }
    for (const auto& dp : d_.derived) preds_[pred_ids_.at(dp.predicate)].derived = true;
    std::function<void(const Effect&)> mark = [&](const Effect& e) {
      if (e.kind == Effect::Kind::kAdd || e.kind == Effect::Kind::kDelete) {
        preds_[pred_ids_.at(e.atom.predicate)].fluent = true;
      }
      for (const auto& c : e.children) mark(c);
    };
    for (const auto& a : d_.actions) mark(a.effect);
  }
  int NewPredicate(const std::string& base, int arity) {
    int id = static_cast<int>(preds_.size());
    preds_.push_back({base + "@" + std::to_string(id), arity, true, false});
    return id;
  }
  bool IsStatic(int pred) const { return !preds_[pred].derived && !preds_[pred].fluent; }

  // ---------- ast -> nnf ----------
  struct ScopeBuilder {
    int scope;
    std::vector<std::pair<std::string, int>> names;  // name -> var id, innermost last
  };
  int AddVar(ScopeBuilder& sb, const TypedName& tn) {
    auto& vars = scopes_[sb.scope];
    int id = static_cast<int>(vars.size());
    vars.push_back({tn.name, DomainOf(tn.types)});
    sb.names.push_back({tn.name, id});
    return id;
  }
  Arg MakeArg(const ScopeBuilder& sb, const std::string& s) const {
    if (!s.empty() && s[0] == '?') {
      for (auto it = sb.names.rbegin(); it != sb.names.rend(); ++it)
        if (it->first == s) return {true, it->second};
      throw Error("undefined variable " + s);
    }
    auto it = object_ids_.find(s);
    if (it == object_ids_.end()) throw Error("unknown object '" + s + "'");
    return {false, it->second};
  }
  Lit MakeLit(const ScopeBuilder& sb, const Atom& a, bool neg) const {
    Lit l;
    l.neg = neg;
    if (a.predicate == "=") {
      l.pred = kEquality;
    } else {
      auto it = pred_ids_.find(a.predicate);
      if (it == pred_ids_.end()) throw Error("unknown predicate '" + a.predicate + "'");
      l.pred = it->second;
    }
    for (const auto& s : a.args) l.args.push_back(MakeArg(sb, s));
    return l;
  }

  F Nnf(const Condition& c, bool neg, ScopeBuilder& sb) {
    F f;
    switch (c.kind) {
      case Condition::Kind::kTrue:
        f.kind = neg ? FK::kFalse : FK::kTrue;
        return f;
      case Condition::Kind::kAtom:
      case Condition::Kind::kEquals:
        f.kind = FK::kLit;
        f.lit = MakeLit(sb, c.atom, neg);
        return f;
      case Condition::Kind::kNot:
        return Nnf(c.children.at(0), !neg, sb);
      case Condition::Kind::kAnd:
      case Condition::Kind::kOr:
        f.kind = ((c.kind == Condition::Kind::kAnd) != neg) ? FK::kAnd : FK::kOr;
        for (const auto& ch : c.children) f.ch.push_back(Nnf(ch, neg, sb));
        return f;
      case Condition::Kind::kImply:
        // a -> b  ==  not a or b
        f.kind = neg ? FK::kAnd : FK::kOr;
        f.ch.push_back(Nnf(c.children.at(0), !neg, sb));
        f.ch.push_back(Nnf(c.children.at(1), neg, sb));
        return f;
      case Condition::Kind::kExists:
      case Condition::Kind::kForall: {
        f.kind = ((c.kind == Condition::Kind::kExists) != neg) ? FK::kExists : FK::kForall;
        size_t mark = sb.names.size();
        for (const auto& v : c.variables) f.vars.push_back(AddVar(sb, v));
        f.ch.push_back(Nnf(c.children.at(0), neg, sb));
        sb.names.resize(mark);
        return f;
      }
    }
    return f;
  }

  static F Negate(const F& f) {
    F g = f;
    switch (f.kind) {
      case FK::kTrue: g.kind = FK::kFalse; break;
      case FK::kFalse: g.kind = FK::kTrue; break;
      case FK::kLit: g.lit.neg = !f.lit.neg; break;
      case FK::kAnd: g.kind = FK::kOr; break;
      case FK::kOr: g.kind = FK::kAnd; break;
      case FK::kExists: g.kind = FK::kForall; break;
      case FK::kForall: g.kind = FK::kExists; break;
    }
    if (f.kind != FK::kLit) {
      for (auto& c : g.ch) c = Negate(c);
    }
    return g;
  }

  static void FreeVars(const F& f, std::set<int>& bound, std::set<int>& out) {
    if (f.kind == FK::kLit) {
      for (const auto& a : f.lit.args)
        if (a.is_var && !bound.count(a.id)) out.insert(a.id);
      return;
    }
    std::vector<int> added;
    for (int v : f.vars)
      if (bound.insert(v).second) added.push_back(v);
    for (const auto& c : f.ch) FreeVars(c, bound, out);
    for (int v : added) bound.erase(v);
  }
  static std::vector<int> FreeVars(const F& f) {
    std::set<int> bound, out;
    FreeVars(f, bound, out);
    return {out.begin(), out.end()};
  }

  // a literal standing for an auxiliary derived predicate defined as `body` over its free variables
  Lit Auxiliary(int scope, const F& body, const std::string& base) {
    std::vector<int> free = FreeVars(body);
    int pred = NewPredicate(base, static_cast<int>(free.size()));
    pending_axioms_.push_back({scope, pred, free, body});
    Lit l;
    l.pred = pred;
    for (int v : free) l.args.push_back({true, v});
    return l;
  }

  // forall x: phi  ==  not (exists x: not phi), the exists part as a new axiom
  F ElimForall(const F& f, int scope) {
    if (f.kind == FK::kForall) {
      F inner;
      inner.kind = FK::kExists;
      inner.vars = f.vars;
      inner.ch.push_back(Negate(f.ch.at(0)));
      F g;
      g.kind = FK::kLit;
      g.lit = Auxiliary(scope, inner, "forall");
      g.lit.neg = true;
      return g;
    }
    F g = f;
    for (auto& c : g.ch) c = ElimForall(c, scope);
    return g;
  }

  static bool SameLit(const Lit& a, const Lit& b) {
    if (a.pred != b.pred || a.args.size() != b.args.size()) return false;
    for (size_t i = 0; i < a.args.size(); ++i)
      if (a.args[i].is_var != b.args[i].is_var || a.args[i].id != b.args[i].id) return false;
    return true;
  }

  // dnf of a forall-free nnf formula; an empty result means false
  std::vector<Conj> Dnf(const F& f, int scope) {
    switch (f.kind) {
      case FK::kTrue:
        return {Conj{}};
      case FK::kFalse:
        return {};
      case FK::kLit:
        return {Conj{{}, {f.lit}}};
      case FK::kExists: {
        auto cs = Dnf(f.ch.at(0), scope);
        for (auto& c : cs) c.vars.insert(c.vars.end(), f.vars.begin(), f.vars.end());
        return cs;
      }
      case FK::kOr: {
        std::vector<Conj> out;
        for (const auto& c : f.ch) {
          auto cs = Dnf(c, scope);
          out.insert(out.end(), cs.begin(), cs.end());
        }
        return out;
      }
      case FK::kAnd: {
        std::vector<std::vector<Conj>> parts;
        for (const auto& c : f.ch) parts.push_back(Dnf(c, scope));
        // keep the product small: the biggest disjunctions become auxiliary axioms
        auto product = [&] {
          double p = 1;
          for (const auto& x : parts) p *= static_cast<double>(x.size());
          return p;
        };
        while (product() > opt_.max_dnf_size) {
          size_t big = 0;
          for (size_t i = 1; i < parts.size(); ++i)
            if (parts[i].size() > parts[big].size()) big = i;
          Lit l = Auxiliary(scope, f.ch[big], "or");
          parts[big] = {Conj{{}, {l}}};
        }
        std::vector<Conj> out{Conj{}};
        for (const auto& part : parts) {
          std::vector<Conj> next;
          for (const auto& a : out) {
            for (const auto& b : part) {
              Conj c = a;
              c.vars.insert(c.vars.end(), b.vars.begin(), b.vars.end());
              c.lits.insert(c.lits.end(), b.lits.begin(), b.lits.end());
              next.push_back(std::move(c));
            }
          }
          out = std::move(next);
        }
        return out;
      }
      case FK::kForall:
        break;
    }
    throw Error("internal: forall left in a normalised formula");
  }

  std::vector<Conj> Normalise(const F& f, int scope) { return Dnf(ElimForall(f, scope), scope); }

  Rule MakeRule(int scope, std::vector<int> vars, const Conj& c) {
    Rule r;
    r.scope = scope;
    r.vars = std::move(vars);
    r.vars.insert(r.vars.end(), c.vars.begin(), c.vars.end());
    for (const auto& l : c.lits) {
      if (l.pred != kEquality && !l.neg) {
        bool dup = false;
        for (const auto& q : r.pos) dup = dup || SameLit(q, l);
        if (!dup) r.pos.push_back(l);
      } else {
        r.other.push_back(l);
      }
    }
    // every variable the literals mention must be bound (e.g. free ones of a forall axiom)
    std::set<int> have(r.vars.begin(), r.vars.end());
    auto note = [&](const Lit& l) {
      for (const auto& a : l.args)
        if (a.is_var && have.insert(a.id).second) r.vars.push_back(a.id);
    };
    for (const auto& l : r.pos) note(l);
    for (const auto& l : r.other) note(l);
    return r;
  }

  void FlattenEffect(const Effect& e, ScopeBuilder& sb, std::vector<int> vars, std::vector<F> conds, LAction& la) {
    switch (e.kind) {
      case Effect::Kind::kAnd:
        for (const auto& c : e.children) FlattenEffect(c, sb, vars, conds, la);
        return;
      case Effect::Kind::kForall: {
        size_t mark = sb.names.size();
        for (const auto& v : e.variables) vars.push_back(AddVar(sb, v));
        FlattenEffect(e.children.at(0), sb, vars, conds, la);
        sb.names.resize(mark);
        return;
      }
      case Effect::Kind::kWhen:
        conds.push_back(Nnf(e.condition, false, sb));
        FlattenEffect(e.children.at(0), sb, vars, conds, la);
        return;
      case Effect::Kind::kIncreaseCost: {
        CostTerm t;
        t.is_number = e.cost.is_number;
        t.number = e.cost.number;
        if (!t.is_number) {
          t.function = e.cost.function.predicate;
          for (const auto& a : e.cost.function.args) t.args.push_back(MakeArg(sb, a));
        }
        la.cost.push_back(t);
        return;
      }
      case Effect::Kind::kAdd:
      case Effect::Kind::kDelete: {
        bool add = e.kind == Effect::Kind::kAdd;
        Lit atom = MakeLit(sb, e.atom, false);
        F cond;
        cond.kind = FK::kAnd;
        cond.ch = conds;
        for (const auto& c : Normalise(cond, sb.scope)) {
          GEffect g;
          g.vars = vars;
          g.vars.insert(g.vars.end(), c.vars.begin(), c.vars.end());
          g.cond = c.lits;
          g.atom = atom;
          g.add = add;
          la.effects.push_back(std::move(g));
        }
        return;
      }
    }
  }

  void NormaliseActions() {
    for (const auto& a : d_.actions) {
      LAction la;
      la.name = a.name;
      la.scope = static_cast<int>(scopes_.size());
      scopes_.emplace_back();
      ScopeBuilder sb{la.scope, {}};
      for (const auto& p : a.parameters) la.params.push_back(AddVar(sb, p));
      F pre = Nnf(a.precondition, false, sb);
      FlattenEffect(a.effect, sb, {}, {}, la);
      int index = static_cast<int>(actions_.size());
      actions_.push_back(std::move(la));
      for (const auto& c : Normalise(pre, actions_[index].scope)) {
        Rule r = MakeRule(actions_[index].scope, actions_[index].params, c);
        r.action = index;
        rules_.push_back(std::move(r));
      }
    }
  }

  void NormaliseAxioms() {
    for (const auto& dp : d_.derived) {
      int scope = static_cast<int>(scopes_.size());
      scopes_.emplace_back();
      ScopeBuilder sb{scope, {}};
      std::vector<int> head;
      for (const auto& p : dp.parameters) head.push_back(AddVar(sb, p));
      F body = Nnf(dp.body, false, sb);
      pending_axioms_.push_back({scope, pred_ids_.at(dp.predicate), head, body});
    }
  }

  void NormaliseGoal() {
    int scope = static_cast<int>(scopes_.size());
    scopes_.emplace_back();
    ScopeBuilder sb{scope, {}};
    F goal = Nnf(p_.goal, false, sb);
    // a plain conjunction of ground literals stays the goal; anything else becomes a goal axiom
    auto cs = Normalise(goal, scope);
    if (cs.empty()) {
      goal_false_ = true;
      return;
    }
    if (cs.size() == 1 && cs[0].vars.empty()) {
      goal_lits_ = cs[0].lits;
      return;
    }
    Lit l = Auxiliary(scope, goal, "goal");
    goal_lits_ = {l};
  }

  void ProcessPendingAxioms() {
    // normalising an axiom may add further auxiliary axioms, hence the index loop
    for (size_t i = 0; i < pending_axioms_.size(); ++i) {
      LAxiom ax = pending_axioms_[i];
      for (const auto& c : Normalise(ax.body, ax.scope)) {
        Rule r = MakeRule(ax.scope, ax.head_vars, c);
        r.head_pred = ax.head_pred;
        for (int v : ax.head_vars) r.head_args.push_back({true, v});
        rules_.push_back(std::move(r));
      }
    }
  }

  // ---------- reachability ----------
  int Intern(const std::vector<int>& key) {
    auto [it, fresh] = atom_ids_.emplace(key, static_cast<int>(atoms_.size()));
    if (fresh) {
      atoms_.push_back(key);
      in_init_.push_back(0);
      queue_.push_back(it->second);
    }
    return it->second;
  }
  int Lookup(const std::vector<int>& key) const {
    auto it = atom_ids_.find(key);
    return it == atom_ids_.end() ? -1 : it->second;
  }
  std::vector<int> Key(const Lit& l, const std::vector<int>& b) const {
    std::vector<int> k;
    k.reserve(l.args.size() + 1);
    k.push_back(l.pred);
    for (const auto& a : l.args) k.push_back(a.is_var ? b[a.id] : a.id);
    return k;
  }
  bool InInit(const std::vector<int>& key) const {
    int id = Lookup(key);
    return id >= 0 && in_init_[id];
  }
  static bool Bound(const Lit& l, const std::vector<int>& b) {
    for (const auto& a : l.args)
      if (a.is_var && b[a.id] < 0) return false;
    return true;
  }
  // checks that are exact during reachability: equality and static literals
  bool StaticOk(const Lit& l, const std::vector<int>& b) const {
    if (l.pred == kEquality) {
      int x = l.args[0].is_var ? b[l.args[0].id] : l.args[0].id;
      int y = l.args[1].is_var ? b[l.args[1].id] : l.args[1].id;
      return (x == y) != l.neg;
    }
    if (!IsStatic(l.pred)) return true;
    return InInit(Key(l, b)) != l.neg;
  }

  size_t IndexKey(int pred, int pos, int obj) const {
    return (static_cast<size_t>(pred) * static_cast<size_t>(max_arity_ + 1) + static_cast<size_t>(pos)) *
               objects_.size() + static_cast<size_t>(obj);
  }

  // bind the literal's variables from a concrete atom; false on mismatch
  bool Unify(const Lit& l, const std::vector<int>& atom, std::vector<int>& b, int scope, std::vector<int>& trail) const {
    for (size_t i = 0; i < l.args.size(); ++i) {
      int o = atom[i + 1];
      const Arg& a = l.args[i];
      if (!a.is_var) {
        if (a.id != o) return false;
      } else if (b[a.id] >= 0) {
        if (b[a.id] != o) return false;
      } else {
        if (!domain_member_[scopes_[scope][a.id].domain][o]) return false;
        b[a.id] = o;
        trail.push_back(a.id);
      }
    }
    return true;
  }

  // enumerate the still-unbound variables of `vars` over their types, checking `checks` as soon as bound
  void EnumerateFree(int scope, const std::vector<int>& vars, size_t i, std::vector<int>& b,
                     const std::vector<Lit>& checks, const std::function<void()>& emit) const {
    while (i < vars.size() && b[vars[i]] >= 0) ++i;
    if (i == vars.size()) {
      for (const auto& l : checks)
        if (!StaticOk(l, b)) return;
      emit();
      return;
    }
    int v = vars[i];
    for (int o : domains_[scopes_[scope][v].domain]) {
      b[v] = o;
      bool ok = true;
      for (const auto& l : checks) {
        bool mentions = false;
        for (const auto& a : l.args) mentions = mentions || (a.is_var && a.id == v);
        if (mentions && Bound(l, b) && !StaticOk(l, b)) {
          ok = false;
          break;
        }
      }
      if (ok) EnumerateFree(scope, vars, i + 1, b, checks, emit);
    }
    b[v] = -1;
  }

  void Join(const Rule& r, int rule_id, std::vector<char>& used, size_t remaining, std::vector<int>& b) {
    if (remaining == 0) {
      std::vector<Lit> checks;
      for (const auto& l : r.other)
        if (l.pred == kEquality || IsStatic(l.pred)) checks.push_back(l);
      EnumerateFree(r.scope, r.vars, 0, b, checks, [&] { Emit(r, rule_id, b); });
      return;
    }
    // the unjoined atom with the most bound arguments goes next
    int best = -1, best_bound = -1;
    for (size_t j = 0; j < r.pos.size(); ++j) {
      if (used[j]) continue;
      int n = 0;
      for (const auto& a : r.pos[j].args) n += (!a.is_var || b[a.id] >= 0) ? 1 : 0;
      if (n > best_bound) {
        best_bound = n;
        best = static_cast<int>(j);
      }
    }
    const Lit& l = r.pos[best];
    const std::vector<int>* cands = &by_pred_[l.pred];
    for (size_t i = 0; i < l.args.size(); ++i) {
      const Arg& a = l.args[i];
      int o = a.is_var ? b[a.id] : a.id;
      if (o < 0) continue;
      auto it = by_arg_.find(IndexKey(l.pred, static_cast<int>(i), o));
      if (it == by_arg_.end()) return;
      if (it->second.size() < cands->size()) cands = &it->second;
    }
    used[best] = 1;
    std::vector<int> trail;
    // the candidate list may grow while we iterate (new atoms are only queued, not indexed), so index by position
    size_t n = cands->size();
    for (size_t k = 0; k < n; ++k) {
      int atom = (*cands)[k];
      trail.clear();
      if (Unify(l, atoms_[atom], b, r.scope, trail)) Join(r, rule_id, used, remaining - 1, b);
      for (int v : trail) b[v] = -1;
    }
    used[best] = 0;
  }

  void Emit(const Rule& r, int rule_id, const std::vector<int>& b) {
    std::vector<int> key;
    key.reserve(r.vars.size() + 1);
    key.push_back(rule_id);
    for (int v : r.vars) key.push_back(b[v]);
    if (!instance_keys_.insert(key).second) return;
    instances_.push_back(std::move(key));
    if (r.action < 0) {
      Intern(Key(Lit{r.head_pred, false, r.head_args}, b));
      return;
    }
    std::vector<int> bb = b;
    for (const auto& e : actions_[r.action].effects) {
      if (!e.add) continue;
      std::vector<Lit> checks;
      for (const auto& l : e.cond)
        if (l.pred == kEquality || IsStatic(l.pred)) checks.push_back(l);
      EnumerateFree(r.scope, e.vars, 0, bb, checks, [&] { Intern(Key(e.atom, bb)); });
    }
  }

  void Reach() {
    for (const auto& p : preds_) max_arity_ = std::max(max_arity_, p.arity);
    by_pred_.resize(preds_.size());
    triggers_.resize(preds_.size());
    for (size_t r = 0; r < rules_.size(); ++r)
      for (size_t i = 0; i < rules_[r].pos.size(); ++i) triggers_[rules_[r].pos[i].pred].push_back({static_cast<int>(r), static_cast<int>(i)});
    for (const auto& a : p_.init) {
      std::vector<int> key{pred_ids_.at(a.predicate)};
      for (const auto& s : a.args) key.push_back(object_ids_.at(s));
      int id = Intern(key);
      in_init_[id] = 1;
    }
    // rules without positive atoms fire once, up front
    for (size_t r = 0; r < rules_.size(); ++r) {
      if (!rules_[r].pos.empty()) continue;
      std::vector<int> b(scopes_[rules_[r].scope].size(), -1);
      std::vector<char> used;
      Join(rules_[r], static_cast<int>(r), used, 0, b);
    }
    size_t head = 0;
    while (head < queue_.size()) {
      int atom = queue_[head++];
      const std::vector<int> key = atoms_[atom];
      by_pred_[key[0]].push_back(atom);
      for (size_t i = 1; i < key.size(); ++i) by_arg_[IndexKey(key[0], static_cast<int>(i - 1), key[i])].push_back(atom);
      for (auto [r, i] : triggers_[key[0]]) {
        const Rule& rule = rules_[r];
        std::vector<int> b(scopes_[rule.scope].size(), -1);
        std::vector<int> trail;
        if (!Unify(rule.pos[i], key, b, rule.scope, trail)) continue;
        std::vector<char> used(rule.pos.size(), 0);
        used[i] = 1;
        Join(rule, r, used, rule.pos.size() - 1, b);
      }
    }
  }

  // ---------- build the propositional task ----------
  std::string AtomName(const std::vector<int>& key) const {
    std::string s = "(" + preds_[key[0]].name;
    for (size_t i = 1; i < key.size(); ++i) s += " " + objects_[key[i]];
    return s + ")";
  }

  int FactOf(int atom) {
    if (atom < 0) return -1;
    if (fact_of_[atom] >= 0) return fact_of_[atom];
    const auto& key = atoms_[atom];
    Fact f;
    f.name = AtomName(key);
    f.predicate = preds_[key[0]].name;
    for (size_t i = 1; i < key.size(); ++i) f.args.push_back(objects_[key[i]]);
    f.derived = preds_[key[0]].derived;
    fact_of_[atom] = static_cast<int>(task_.facts.size());
    task_.facts.push_back(std::move(f));
    return fact_of_[atom];
  }

  // resolve literals to fact ids; false if the conjunction can never hold
  bool Resolve(const std::vector<Lit>& lits, const std::vector<int>& b, std::vector<int>& pos, std::vector<int>& neg) {
    for (const auto& l : lits) {
      if (l.pred == kEquality || IsStatic(l.pred)) {
        if (!StaticOk(l, b)) return false;
        continue;
      }
      int atom = Lookup(Key(l, b));
      if (l.neg) {
        if (atom >= 0) neg.push_back(FactOf(atom));
      } else {
        if (atom < 0) return false;
        pos.push_back(FactOf(atom));
      }
    }
    auto tidy = [](std::vector<int>& v) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
    };
    tidy(pos);
    tidy(neg);
    for (int f : pos)
      if (std::binary_search(neg.begin(), neg.end(), f)) return false;
    return true;
  }

  double CostOf(const LAction& la, const std::vector<int>& b) const {
    double total = 0;
    for (const auto& t : la.cost) {
      if (t.is_number) {
        total += t.number;
        continue;
      }
      bool found = false;
      for (const auto& nf : p_.numeric_init) {
        if (nf.function.predicate != t.function || nf.function.args.size() != t.args.size()) continue;
        bool same = true;
        for (size_t i = 0; i < t.args.size() && same; ++i) {
          int o = t.args[i].is_var ? b[t.args[i].id] : t.args[i].id;
          same = objects_[o] == nf.function.args[i];
        }
        if (same) {
          total += nf.value;
          found = true;
          break;
        }
      }
      if (!found) {
        std::string s = "(" + t.function;
        for (const auto& a : t.args) s += " " + objects_[a.is_var ? b[a.id] : a.id];
        throw Error("problem '" + p_.name + "': action '" + la.name + "' needs the cost " + s + ")" +
                    ", which :init does not define");
      }
    }
    return total;
  }

  Task Build() {
    task_.domain_name = d_.name;
    task_.problem_name = p_.name;
    task_.unit_cost = !p_.minimize_total_cost;
    fact_of_.assign(atoms_.size(), -1);
    // basic facts first keeps fact ids of the initial state small and readable
    for (size_t a = 0; a < atoms_.size(); ++a)
      if (!IsStatic(atoms_[a][0]) && !preds_[atoms_[a][0]].derived) FactOf(static_cast<int>(a));
    task_.stats.reachable_atoms = static_cast<int>(atoms_.size());
    for (const auto& key : instances_) {
      const Rule& r = rules_[key[0]];
      std::vector<int> b(scopes_[r.scope].size(), -1);
      for (size_t i = 0; i < r.vars.size(); ++i) b[r.vars[i]] = key[i + 1];
      if (r.action < 0) {
        ++task_.stats.axiom_instances;
        Axiom ax;
        std::vector<Lit> all = r.pos;
        all.insert(all.end(), r.other.begin(), r.other.end());
        if (!Resolve(all, b, ax.body_pos, ax.body_neg)) continue;
        ax.head = FactOf(Lookup(Key(Lit{r.head_pred, false, r.head_args}, b)));
        ax.layer = r.head_pred;  // replaced by the stratum below
        task_.axioms.push_back(std::move(ax));
        continue;
      }
      ++task_.stats.action_instances;
      const LAction& la = actions_[r.action];
      Operator op;
      op.action = la.name;
      op.name = "(" + la.name;
      for (int v : la.params) {
        op.args.push_back(objects_[b[v]]);
        op.name += " " + objects_[b[v]];
      }
      op.name += ")";
      std::vector<Lit> all = r.pos;
      all.insert(all.end(), r.other.begin(), r.other.end());
      if (!Resolve(all, b, op.pre_pos, op.pre_neg)) continue;
      for (const auto& e : la.effects) {
        std::vector<Lit> checks;
        for (const auto& l : e.cond)
          if (l.pred == kEquality || IsStatic(l.pred)) checks.push_back(l);
        EnumerateFree(r.scope, e.vars, 0, b, checks, [&] {
          ConditionalEffect ce;
          if (!Resolve(e.cond, b, ce.cond_pos, ce.cond_neg)) return;
          int atom = Lookup(Key(e.atom, b));
          if (atom < 0) return;  // deleting what can never hold
          ce.fact = FactOf(atom);
          ce.add = e.add;
          // conditions the precondition already decides
          for (int f : ce.cond_pos)
            if (std::binary_search(op.pre_neg.begin(), op.pre_neg.end(), f)) return;
          for (int f : ce.cond_neg)
            if (std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), f)) return;
          std::erase_if(ce.cond_pos, [&](int f) { return std::binary_search(op.pre_pos.begin(), op.pre_pos.end(), f); });
          std::erase_if(ce.cond_neg, [&](int f) { return std::binary_search(op.pre_neg.begin(), op.pre_neg.end(), f); });
          if (ce.cond_pos.empty() && ce.cond_neg.empty()) {
            (ce.add ? op.adds : op.dels).push_back(ce.fact);
          } else {
            op.conditional.push_back(std::move(ce));
          }
        });
      }
      auto tidy = [](std::vector<int>& v) {
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
      };
      tidy(op.adds);
      tidy(op.dels);
      std::erase_if(op.dels, [&](int f) { return std::binary_search(op.adds.begin(), op.adds.end(), f); });
      if (op.adds.empty() && op.dels.empty() && op.conditional.empty()) continue;
      if (!task_.unit_cost) {
        double c = CostOf(la, b);
        if (std::abs(c - std::round(c)) > 1e-9) {
          throw Error("problem '" + p_.name + "': " + op.name + " has a non-integer cost " + std::to_string(c));
        }
        op.cost = static_cast<int>(std::llround(c));
      }
      task_.operators.push_back(std::move(op));
    }
    Stratify();
    // initial state and goal
    for (const auto& a : p_.init) {
      std::vector<int> key{pred_ids_.at(a.predicate)};
      for (const auto& s : a.args) key.push_back(object_ids_.at(s));
      if (!IsStatic(key[0])) task_.initial_facts.push_back(FactOf(Lookup(key)));
    }
    std::sort(task_.initial_facts.begin(), task_.initial_facts.end());
    task_.initial_facts.erase(std::unique(task_.initial_facts.begin(), task_.initial_facts.end()), task_.initial_facts.end());
    std::vector<int> none;
    if (goal_false_ || !Resolve(goal_lits_, none, task_.goal_pos, task_.goal_neg)) task_.goal_impossible = true;
    task_.BuildIndex();
    return std::move(task_);
  }

  // predicate-level strata: a head is at least as high as positive body predicates and above negative ones
  void Stratify() {
    std::vector<int> layer(preds_.size(), 0);
    struct Edge {
      int from, to;
      bool strict;
    };
    std::set<std::tuple<int, int, bool>> edges;
    for (const auto& r : rules_) {
      if (r.action >= 0) continue;
      for (const auto& l : r.pos)
        if (l.pred != kEquality && preds_[l.pred].derived) edges.insert({l.pred, r.head_pred, false});
      for (const auto& l : r.other)
        if (l.pred != kEquality && preds_[l.pred].derived) edges.insert({l.pred, r.head_pred, l.neg});
    }
    int num_derived = 0;
    for (const auto& p : preds_) num_derived += p.derived ? 1 : 0;
    bool changed = true;
    while (changed) {
      changed = false;
      for (const auto& [from, to, strict] : edges) {
        int need = layer[from] + (strict ? 1 : 0);
        if (layer[to] < need) {
          layer[to] = need;
          changed = true;
          if (need > num_derived) {
            throw Error("domain '" + d_.name + "': derived predicate '" + preds_[to].name +
                        "' depends negatively on itself (the axioms are not stratified)");
          }
        }
      }
    }
    // compact the used layers to 0..n-1
    std::set<int> used;
    for (const auto& ax : task_.axioms) used.insert(layer[ax.layer]);
    std::map<int, int> compact;
    for (int l : used) compact[l] = static_cast<int>(compact.size());
    for (auto& ax : task_.axioms) ax.layer = compact[layer[ax.layer]];
    task_.num_axiom_layers = static_cast<int>(compact.size());
  }

  const Domain& d_;
  const Problem& p_;
  GroundingOptions opt_;

  std::vector<std::string> objects_;
  std::vector<std::vector<std::string>> object_types_;
  std::unordered_map<std::string, int> object_ids_;
  std::map<std::vector<std::string>, int> domain_ids_;
  std::vector<std::vector<int>> domains_;
  std::vector<std::vector<char>> domain_member_;

  std::vector<Pred> preds_;
  std::unordered_map<std::string, int> pred_ids_;
  std::vector<std::vector<Var>> scopes_;
  std::vector<LAction> actions_;
  std::vector<LAxiom> pending_axioms_;
  std::vector<Rule> rules_;
  std::vector<Lit> goal_lits_;
  bool goal_false_ = false;

  int max_arity_ = 0;
  std::unordered_map<std::vector<int>, int, VecHash> atom_ids_;
  std::vector<std::vector<int>> atoms_;
  std::vector<char> in_init_;
  std::vector<int> queue_;
  std::vector<std::vector<int>> by_pred_;
  std::unordered_map<size_t, std::vector<int>> by_arg_;
  std::vector<std::vector<std::pair<int, int>>> triggers_;
  std::unordered_set<std::vector<int>, VecHash> instance_keys_;
  std::vector<std::vector<int>> instances_;

  Task task_;
  std::vector<int> fact_of_;
};

}  // namespace
}  // namespace internal

Task BuildTask(const Domain& domain, const Problem& problem, const GroundingOptions& options) {
  return internal::Grounder(domain, problem, options).Run();
}

}  // namespace pushtamp::pddl
