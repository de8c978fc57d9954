// lifted plan replay: a second, independent semantics for checking the grounder and the search
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "engine/common/error.h"
#include "engine/pddl/plan.h"

namespace pushtamp::pddl {

namespace {

using Binding = std::map<std::string, std::string>;

class LiftedModel {
 public:
  LiftedModel(const Domain& d, const Problem& p) : d_(d), p_(p) {
    for (const auto& c : d.constants) objects_.push_back(c);
    for (const auto& o : p.objects) objects_.push_back(o);
    for (const auto& a : p.init) basic_.insert(Key(a.predicate, a.args));
    for (const auto& dp : d.derived) derived_preds_.insert(dp.predicate);
    Stratify();
  }

  std::string Key(const std::string& pred, const std::vector<std::string>& args) const {
    std::string k = "(" + pred;
    for (const auto& a : args) k += " " + a;
    return k + ")";
  }

  bool IsA(const std::string& type, const std::string& ancestor, int depth = 0) const {
    if (type == ancestor || ancestor == "object") return true;
    auto it = d_.types.find(type);
    if (it == d_.types.end() || depth > 64) return false;
    for (const auto& p : it->second)
      if (IsA(p, ancestor, depth + 1)) return true;
    return false;
  }
  bool Fits(const TypedName& object, const std::vector<std::string>& types) const {
    for (const auto& ot : object.types) {
      bool ok = false;
      for (const auto& t : types) ok = ok || IsA(ot, t);
      if (!ok) return false;
    }
    return true;
  }
  std::vector<std::string> ObjectsOf(const std::vector<std::string>& types) const {
    std::vector<std::string> out;
    for (const auto& o : objects_)
      if (Fits(o, types)) out.push_back(o.name);
    return out;
  }
  const TypedName* Object(const std::string& name) const {
    for (const auto& o : objects_)
      if (o.name == name) return &o;
    return nullptr;
  }

  std::vector<std::string> Ground(const std::vector<std::string>& args, const Binding& b) const {
    std::vector<std::string> out;
    for (const auto& a : args) {
      auto it = b.find(a);
      out.push_back(it == b.end() ? a : it->second);
    }
    return out;
  }

  bool Holds(const std::string& key) const { return basic_.count(key) || derived_.count(key); }

  // every combination of objects for the variables, calling f until it returns true
  bool AnyBinding(const std::vector<TypedName>& vars, size_t i, Binding& b, const std::function<bool()>& f) const {
    if (i == vars.size()) return f();
    for (const auto& o : ObjectsOf(vars[i].types)) {
      b[vars[i].name] = o;
      if (AnyBinding(vars, i + 1, b, f)) {
        b.erase(vars[i].name);
        return true;
      }
    }
    b.erase(vars[i].name);
    return false;
  }

  bool Eval(const Condition& c, Binding& b) const {
    switch (c.kind) {
      case Condition::Kind::kTrue: return true;
      case Condition::Kind::kAtom: return Holds(Key(c.atom.predicate, Ground(c.atom.args, b)));
      case Condition::Kind::kEquals: {
        auto g = Ground(c.atom.args, b);
        return g[0] == g[1];
      }
      case Condition::Kind::kNot: return !Eval(c.children[0], b);
      case Condition::Kind::kAnd:
        for (const auto& ch : c.children)
          if (!Eval(ch, b)) return false;
        return true;
      case Condition::Kind::kOr:
        for (const auto& ch : c.children)
          if (Eval(ch, b)) return true;
        return false;
      case Condition::Kind::kImply: return !Eval(c.children[0], b) || Eval(c.children[1], b);
      case Condition::Kind::kExists: {
        Binding inner = b;
        return AnyBinding(c.variables, 0, inner, [&] { return Eval(c.children[0], inner); });
      }
      case Condition::Kind::kForall: {
        Binding inner = b;
        return !AnyBinding(c.variables, 0, inner, [&] { return !Eval(c.children[0], inner); });
      }
    }
    return false;
  }

  // derived atoms of the current basic state, stratum by stratum, naive fixpoint
  void Derive() {
    derived_.clear();
    for (const auto& stratum : strata_) {
      for (bool changed = true; changed;) {
        changed = false;
        for (const DerivedPredicate* dp : stratum) {
          Binding b;
          AnyBinding(dp->parameters, 0, b, [&] {
            std::vector<std::string> args;
            for (const auto& p : dp->parameters) args.push_back(b.at(p.name));
            std::string key = Key(dp->predicate, args);
            if (!derived_.count(key) && Eval(dp->body, b)) {
              derived_.insert(key);
              changed = true;
            }
            return false;
          });
        }
      }
    }
  }

  void CollectEffects(const Effect& e, Binding& b, std::vector<std::string>& adds, std::vector<std::string>& dels,
                      double& cost) const {
    switch (e.kind) {
      case Effect::Kind::kAnd:
        for (const auto& ch : e.children) CollectEffects(ch, b, adds, dels, cost);
        return;
      case Effect::Kind::kAdd: adds.push_back(Key(e.atom.predicate, Ground(e.atom.args, b))); return;
      case Effect::Kind::kDelete: dels.push_back(Key(e.atom.predicate, Ground(e.atom.args, b))); return;
      case Effect::Kind::kWhen:
        if (Eval(e.condition, b)) CollectEffects(e.children[0], b, adds, dels, cost);
        return;
      case Effect::Kind::kForall: {
        Binding inner = b;
        AnyBinding(e.variables, 0, inner, [&] {
          CollectEffects(e.children[0], inner, adds, dels, cost);
          return false;
        });
        return;
      }
      case Effect::Kind::kIncreaseCost:
        if (e.cost.is_number) {
          cost += e.cost.number;
        } else {
          auto args = Ground(e.cost.function.args, b);
          bool found = false;
          for (const auto& nf : p_.numeric_init)
            if (nf.function.predicate == e.cost.function.predicate && nf.function.args == args) {
              cost += nf.value;
              found = true;
            }
          if (!found) throw Error("no value for cost function " + Key(e.cost.function.predicate, args));
        }
        return;
    }
  }

  const Domain& d_;
  const Problem& p_;
  std::vector<TypedName> objects_;
  std::set<std::string> basic_, derived_, derived_preds_;
  std::vector<std::vector<const DerivedPredicate*>> strata_;

 private:
  void Mentions(const Condition& c, bool strict, bool neg, std::map<std::string, int>& need) const {
    if (c.kind == Condition::Kind::kAtom && derived_preds_.count(c.atom.predicate)) {
      int& n = need[c.atom.predicate];
      n = std::max(n, (strict || neg) ? 1 : 0);
    }
    bool universal = (c.kind == Condition::Kind::kForall) != neg &&
                     (c.kind == Condition::Kind::kForall || c.kind == Condition::Kind::kExists);
    for (size_t i = 0; i < c.children.size(); ++i) {
      bool flip = c.kind == Condition::Kind::kNot || (c.kind == Condition::Kind::kImply && i == 0);
      Mentions(c.children[i], strict || universal, flip ? !neg : neg, need);
    }
  }
  void Stratify() {
    std::map<std::string, int> level;
    for (const auto& dp : d_.derived) level[dp.predicate] = 0;
    for (size_t round = 0; round <= d_.derived.size() + 1; ++round) {
      for (const auto& dp : d_.derived) {
        std::map<std::string, int> need;
        Mentions(dp.body, false, false, need);
        for (const auto& [q, strict] : need) level[dp.predicate] = std::max(level[dp.predicate], level[q] + strict);
      }
    }
    int top = 0;
    for (const auto& [q, l] : level) top = std::max(top, l);
    strata_.assign(top + 1, {});
    for (const auto& dp : d_.derived) strata_[level[dp.predicate]].push_back(&dp);
  }
};

}  // namespace

ValidationResult ValidatePlanLifted(const Domain& domain, const Problem& problem, const std::vector<std::string>& steps) {
  ValidationResult r;
  LiftedModel m(domain, problem);
  m.Derive();
  double cost = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    std::string where = "step " + std::to_string(i + 1) + " " + steps[i];
    r.failed_step = static_cast<int>(i);
    std::istringstream in(steps[i].substr(1, steps[i].size() - 2));
    std::string name, w;
    in >> name;
    std::vector<std::string> args;
    while (in >> w) args.push_back(w);
    const Action* action = nullptr;
    for (const auto& a : domain.actions)
      if (a.name == name) action = &a;
    if (!action || action->parameters.size() != args.size()) {
      r.message = where + ": no action '" + name + "' with " + std::to_string(args.size()) + " parameters";
      return r;
    }
    Binding b;
    for (size_t k = 0; k < args.size(); ++k) {
      const TypedName* o = m.Object(args[k]);
      if (!o || !m.Fits(*o, action->parameters[k].types)) {
        r.message = where + ": argument '" + args[k] + "' is not an object of the parameter's type";
        return r;
      }
      b[action->parameters[k].name] = args[k];
    }
    if (!m.Eval(action->precondition, b)) {
      r.message = where + ": precondition does not hold";
      return r;
    }
    std::vector<std::string> adds, dels;
    double c = 0;
    m.CollectEffects(action->effect, b, adds, dels, c);
    cost += problem.minimize_total_cost ? c : 1;
    for (const auto& k : dels) m.basic_.erase(k);
    for (const auto& k : adds) m.basic_.insert(k);
    m.Derive();
  }
  r.failed_step = static_cast<int>(steps.size());
  Binding none;
  if (!m.Eval(problem.goal, none)) {
    r.message = "after the last step the goal does not hold";
    return r;
  }
  r.valid = true;
  r.failed_step = -1;
  r.cost = static_cast<int>(cost + 0.5);
  r.message = "plan valid (lifted replay), " + std::to_string(steps.size()) + " steps";
  return r;
}

}  // namespace pushtamp::pddl
