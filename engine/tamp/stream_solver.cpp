#include "engine/tamp/stream_solver.h"

#include <algorithm>
#include <functional>
#include <unordered_set>

#include "engine/common/error.h"
#include "engine/pddl/task.h"

namespace pushtamp::tamp {

bool StreamSolver::BindingLess::operator()(const Binding& a, const Binding& b) const {
  // the priority queue pops the largest: fewer visits first, then deeper, then older
  if (a.visits != b.visits) return a.visits > b.visits;
  if (a.index != b.index) return a.index < b.index;
  return a.order > b.order;
}

namespace {

std::string StreamTag(int stream) {
  std::string t = "#";
  t += std::to_string(stream);
  return t;
}

void CollectEffects(const pddl::Effect& e, std::set<std::string>& out) {
  if (e.kind == pddl::Effect::Kind::kAdd || e.kind == pddl::Effect::Kind::kDelete) out.insert(e.atom.predicate);
  for (const auto& c : e.children) CollectEffects(c, out);
}

std::string NegatedName(const std::string& predicate) { return "not-" + predicate; }

// "(not (P ...))" of each negated predicate becomes "(not-P ...)"
void RewriteNegated(pddl::Condition& c, const std::set<std::string>& negated) {
  using K = pddl::Condition::Kind;
  if (c.kind == K::kNot && c.children[0].kind == K::kAtom && negated.count(c.children[0].atom.predicate)) {
    pddl::Atom a = c.children[0].atom;
    a.predicate = NegatedName(a.predicate);
    c.kind = K::kAtom;
    c.atom = std::move(a);
    c.children.clear();
    return;
  }
  for (auto& ch : c.children) RewriteNegated(ch, negated);
}

// the conjunction holds each domain atom of the test, over the args the negated atom gives its inputs
bool HoldsDomainAtoms(const pddl::Condition& conj, const StreamDecl& test, const std::vector<int>& input_of_arg,
                      const pddl::Atom& negated) {
  std::map<std::string, std::string> term;
  for (size_t j = 0; j < negated.args.size(); ++j) term[test.inputs[input_of_arg[j]]] = negated.args[j];
  for (const pddl::Atom& d : test.domain) {
    std::vector<std::string> args;
    for (const std::string& a : d.args) args.push_back(term.count(a) ? term.at(a) : a);
    bool found = false;
    for (const auto& ch : conj.children) {
      found |= ch.kind == pddl::Condition::Kind::kAtom && ch.atom.predicate == d.predicate && ch.atom.args == args;
    }
    if (!found) return false;
  }
  return true;
}

}  // namespace

StreamSolver::StreamSolver(const pddl::Domain& domain, const StreamFile& streams, const StreamRegistry& registry,
                           const StreamProblem& problem, const AlgorithmOptions& options)
    : domain_(domain), streams_(streams), registry_(registry), options_(options) {
  CheckStreams(streams, domain);
  CheckBindings(streams, registry);
  for (const StreamDecl& s : streams.streams) {
    const StreamImpl& impl = registry.at(s.name);
    cost_class_.push_back(impl.cost_class);
    work_.push_back(impl.work >= 0 ? impl.work : impl.cost_class >= 2 ? 100.0 : 1.0);
    for (const auto& a : s.certified) certified_predicates_.insert(a.predicate);
    eager_.push_back(std::find(options.eager_streams.begin(), options.eager_streams.end(), s.name) !=
                     options.eager_streams.end());
  }
  for (const pddl::Action& a : domain.actions) CollectEffects(a.effect, fluent_predicates_);
  SetUpNegatedTests(problem.goal);
  for (const auto& c : domain.constants) AddObject(c.name, nullptr, false, -1);
  for (const auto& [name, value] : problem.objects) {
    if (object_index_.count(name)) throw Error("tamp: object '" + name + "' given twice");
    AddObject(name, value, false, -1);
  }
  for (const pddl::Atom& a : problem.init) {
    GFact f{a.predicate, {}};
    for (const std::string& n : a.args) {
      auto it = object_index_.find(n);
      if (it == object_index_.end()) throw Error("tamp: init fact (" + a.predicate + " ...) names unknown object '" + n + "'");
      f.args.push_back(it->second);
    }
    if (fluent_predicates_.count(a.predicate)) {
      fluent_init_.push_back(f);
    } else {
      AddRealFact(f);
    }
  }
  goal_ = problem.goal;
  complexity_ = options.initial_complexity;
}

void StreamSolver::SetUpNegatedTests(const pddl::Condition& goal) {
  using K = pddl::Condition::Kind;
  negated_.assign(streams_.streams.size(), false);
  plan_domain_ = domain_;
  plan_goal_ = goal;
  if (options_.algorithm != Algorithm::kAdaptive || !options_.negate_tests) return;
  std::set<std::string> rewritten;
  for (size_t si = 0; si < streams_.streams.size(); ++si) {
    const StreamDecl& decl = streams_.streams[si];
    if (!decl.is_test() || decl.certified.size() != 1) continue;
    const pddl::Atom& c = decl.certified[0];
    // the certified args are the inputs, each once; no other stream certifies or consumes it
    Negated n{static_cast<int>(si), {}};
    bool ok = c.args.size() == decl.inputs.size() && !fluent_predicates_.count(c.predicate) &&
              !domain_.FindPredicate(NegatedName(c.predicate));
    for (const std::string& a : c.args) {
      const auto at = std::find(decl.inputs.begin(), decl.inputs.end(), a);
      const int pos = static_cast<int>(at - decl.inputs.begin());
      ok &= at != decl.inputs.end() && std::find(n.input_of_arg.begin(), n.input_of_arg.end(), pos) == n.input_of_arg.end();
      n.input_of_arg.push_back(pos);
    }
    for (size_t sj = 0; sj < streams_.streams.size() && ok; ++sj) {
      const StreamDecl& other = streams_.streams[sj];
      for (const auto& a : other.certified) ok &= sj == si || a.predicate != c.predicate;
      for (const auto& a : other.domain) ok &= a.predicate != c.predicate;
    }
    if (!ok) continue;
    // every use reads "(not (P ...))" inside a conjunction that holds the test's domain atoms
    int uses = 0;
    std::function<void(const pddl::Condition&, const pddl::Condition*)> visit = [&](const pddl::Condition& x,
                                                                                    const pddl::Condition* conj) {
      if (x.kind == K::kAtom && x.atom.predicate == c.predicate) ok = false;
      if (x.kind == K::kNot && x.children[0].kind == K::kAtom && x.children[0].atom.predicate == c.predicate) {
        ++uses;
        ok &= conj != nullptr && HoldsDomainAtoms(*conj, decl, n.input_of_arg, x.children[0].atom);
        return;
      }
      for (const auto& ch : x.children) visit(ch, x.kind == K::kAnd ? &x : nullptr);
    };
    for (const auto& a : domain_.actions) visit(a.precondition, nullptr);
    for (const auto& d : domain_.derived) visit(d.body, nullptr);
    visit(goal, nullptr);
    if (!ok || uses == 0) continue;
    negated_[si] = true;
    negated_by_predicate_[c.predicate] = n;
    rewritten.insert(c.predicate);
    pddl::PredicateDecl p = *domain_.FindPredicate(c.predicate);
    p.name = NegatedName(c.predicate);
    plan_domain_.predicates.push_back(std::move(p));
  }
  for (auto& a : plan_domain_.actions) RewriteNegated(a.precondition, rewritten);
  for (auto& d : plan_domain_.derived) RewriteNegated(d.body, rewritten);
  RewriteNegated(plan_goal_, rewritten);
}

std::vector<int> StreamSolver::NegatedInputs(const Negated& n, const std::vector<int>& args) const {
  std::vector<int> inputs(args.size(), -1);
  for (size_t j = 0; j < args.size(); ++j) inputs[n.input_of_arg[j]] = args[j];
  return inputs;
}

std::string StreamSolver::Key(const std::string& predicate, const std::vector<int>& args) {
  // the name, a terminator, then the ids' bytes: unique, and cheaper than decimal text
  std::string k;
  k.reserve(predicate.size() + 1 + args.size() * sizeof(int));
  k += predicate;
  k.push_back('\0');
  k.append(reinterpret_cast<const char*>(args.data()), args.size() * sizeof(int));
  return k;
}

std::vector<size_t> StreamSolver::DomainSizes(int stream, bool optimistic) const {
  std::vector<size_t> sizes;
  for (const pddl::Atom& a : streams_.streams[stream].domain) {
    auto r = real_index_.find(a.predicate);
    sizes.push_back(r == real_index_.end() ? 0 : r->second.size());
    if (!optimistic) continue;
    auto o = opt_index_.find(a.predicate);
    sizes.push_back(o == opt_index_.end() ? 0 : o->second.size());
  }
  return sizes;
}

int StreamSolver::AddObject(const std::string& name, ValuePtr value, bool optimistic, int producer) {
  const int id = static_cast<int>(objects_.size());
  objects_.push_back({name, std::move(value), optimistic, producer});
  object_index_[name] = id;
  return id;
}

int StreamSolver::InstanceOf(int stream, const std::vector<int>& inputs) {
  const std::string key = Key(StreamTag(stream), inputs);
  auto it = instance_index_.find(key);
  if (it != instance_index_.end()) return it->second;
  const int id = static_cast<int>(instances_.size());
  auto inst = std::make_unique<Instance>();
  inst->stream = stream;
  inst->inputs = inputs;
  for (size_t k = 0; k < streams_.streams[stream].outputs.size(); ++k) {
    std::string name = "#o";
    name += std::to_string(counter_++);
    inst->opt_outputs.push_back(AddObject(name, nullptr, true, id));
  }
  instances_.push_back(std::move(inst));
  instance_index_[key] = id;
  stats_.instances = static_cast<int>(instances_.size());
  return id;
}

void StreamSolver::AddRealFact(const GFact& f) {
  const std::string key = Key(f.predicate, f.args);
  auto [it, fresh] = facts_.try_emplace(key);
  if (!fresh) return;
  it->second.fact = f;
  it->second.real = true;
  // a negated test's pass changes nothing the planner sees (it was assumed)
  it->second.negated = negated_by_predicate_.count(f.predicate) > 0;
  real_index_[f.predicate].push_back(&it->second);
  real_order_.push_back(&it->second);
  if (!it->second.negated) new_facts_ = true;
  stats_.real_facts = static_cast<int>(facts_.size());
}

int StreamSolver::Evaluate(int instance) {
  Instance& inst = *instances_[instance];
  if (inst.exhausted) return 0;
  const StreamDecl& decl = streams_.streams[inst.stream];
  if (!inst.gen) {
    std::vector<ValuePtr> values;
    for (int i : inst.inputs) values.push_back(objects_[i].value);
    inst.gen = registry_.at(decl.name).make(values);
  }
  const std::vector<std::vector<ValuePtr>> outs = inst.gen->Next();
  stream_work_ += work_[inst.stream];
  ++inst.calls;
  ++stats_.stream_calls;
  ++stats_.calls_by_stream[decl.name];
  inst.exhausted = inst.gen->exhausted();
  if (negated_[inst.stream] && outs.empty()) {
    // a failed negated test: the planner learns it as "(not-P ...)"
    const Negated& n = negated_by_predicate_.at(decl.certified[0].predicate);
    GFact f{NegatedName(decl.certified[0].predicate), {}};
    for (int in : n.input_of_arg) f.args.push_back(inst.inputs[in]);
    negated_failures_.push_back(std::move(f));
    new_facts_ = true;
  }
  int fresh = 0;
  for (const auto& out : outs) {
    if (out.size() != decl.outputs.size()) {
      throw Error("tamp: stream " + decl.name + " returned " + std::to_string(out.size()) + " outputs, declared " +
                  std::to_string(decl.outputs.size()));
    }
    std::vector<int> ids;
    for (size_t k = 0; k < out.size(); ++k) {
      const std::string prefix = decl.outputs[k].substr(1);
      ids.push_back(AddObject(prefix + std::to_string(counter_++), out[k], false, -1));
    }
    // certified facts over the inputs and these outputs
    for (const pddl::Atom& a : decl.certified) {
      GFact f{a.predicate, {}};
      for (const std::string& v : a.args) {
        auto in = std::find(decl.inputs.begin(), decl.inputs.end(), v);
        if (in != decl.inputs.end()) {
          f.args.push_back(inst.inputs[in - decl.inputs.begin()]);
        } else {
          auto o = std::find(decl.outputs.begin(), decl.outputs.end(), v);
          f.args.push_back(o != decl.outputs.end() ? ids[o - decl.outputs.begin()] : object_index_.at(v));
        }
      }
      AddRealFact(f);
    }
    inst.results.push_back(std::move(ids));
    ++fresh;
  }
  return fresh;
}

std::vector<std::pair<std::vector<int>, int>> StreamSolver::Candidates(int stream, bool optimistic) const {
  const StreamDecl& s = streams_.streams[stream];
  std::vector<std::pair<std::vector<int>, int>> out;
  std::vector<int> binding(s.inputs.size(), -1);
  std::function<void(size_t, int)> join = [&](size_t k, int cx) {
    if (k == s.domain.size()) {
      out.emplace_back(binding, cx);
      return;
    }
    const pddl::Atom& atom = s.domain[k];
    auto visit = [&](const std::vector<const FactInfo*>& list) {
      for (size_t i = 0; i < list.size(); ++i) {
        const FactInfo* f = list[i];
        std::vector<int> set_here;
        bool ok = true;
        for (size_t j = 0; j < atom.args.size() && ok; ++j) {
          const std::string& a = atom.args[j];
          if (a[0] == '?') {
            const int pos = static_cast<int>(std::find(s.inputs.begin(), s.inputs.end(), a) - s.inputs.begin());
            if (binding[pos] < 0) {
              binding[pos] = f->fact.args[j];
              set_here.push_back(pos);
            } else if (binding[pos] != f->fact.args[j]) {
              ok = false;
            }
          } else {
            auto it = object_index_.find(a);
            ok = it != object_index_.end() && it->second == f->fact.args[j];
          }
        }
        if (ok) join(k + 1, std::max(cx, f->complexity));
        for (int p : set_here) binding[p] = -1;
      }
    };
    auto r = real_index_.find(atom.predicate);
    if (r != real_index_.end()) visit(r->second);
    if (optimistic) {
      auto o = opt_index_.find(atom.predicate);
      if (o != opt_index_.end()) visit(o->second);
    }
  };
  join(0, 0);
  return out;
}

bool StreamSolver::Instantiate(int limit) {
  opt_.clear();
  opt_index_.clear();
  opt_order_.clear();
  bool pruned = false;
  deferred_skipped_ = false;
  std::unordered_set<std::string> seen;
  // a stream whose domain predicates have the facts they had at its last join has no new candidates
  const std::vector<size_t> never{SIZE_MAX};
  std::vector<std::vector<size_t>> joined_at(streams_.streams.size(), never);
  negated_joined_at_.resize(streams_.streams.size(), never);
  bool changed = true;
  while (changed) {
    changed = false;
    for (int si = 0; si < static_cast<int>(streams_.streams.size()); ++si) {
      const StreamDecl& decl = streams_.streams[si];
      if (negated_[si]) {
        // no optimistic facts: the planner assumes every unevaluated negated test passes
        if (!eager_[si]) continue;
        std::vector<size_t> sizes = DomainSizes(si, false);
        if (sizes == negated_joined_at_[si]) continue;
        negated_joined_at_[si] = std::move(sizes);
        for (const auto& [inputs, cx] : Candidates(si, false)) {
          const int id = InstanceOf(si, inputs);
          if (instances_[id]->calls == 0) Evaluate(id);
        }
        continue;
      }
      std::vector<size_t> sizes = DomainSizes(si, true);
      if (sizes == joined_at[si]) continue;
      joined_at[si] = std::move(sizes);
      for (const auto& [inputs, cx] : Candidates(si, true)) {
        const std::string key = Key(StreamTag(si), inputs);
        if (!seen.insert(key).second) continue;
        const int id = InstanceOf(si, inputs);
        bool all_real = true;
        for (int i : inputs) all_real &= !objects_[i].optimistic;
        if (all_real && eager_[si] && instances_[id]->calls == 0) {
          Evaluate(id);
          changed = true;
        }
        const Instance& inst = *instances_[id];
        if (inst.exhausted) continue;
        if (!include_deferred_ && inst.gen && inst.gen->deferred()) {
          deferred_skipped_ = true;
          continue;
        }
        const int c = cx + 1 + inst.calls;
        if (c > limit) {
          pruned = true;
          continue;
        }
        for (const pddl::Atom& a : decl.certified) {
          GFact f{a.predicate, {}};
          for (const std::string& v : a.args) {
            auto in = std::find(decl.inputs.begin(), decl.inputs.end(), v);
            if (in != decl.inputs.end()) {
              f.args.push_back(inputs[in - decl.inputs.begin()]);
            } else {
              auto o = std::find(decl.outputs.begin(), decl.outputs.end(), v);
              f.args.push_back(o != decl.outputs.end() ? inst.opt_outputs[o - decl.outputs.begin()] : object_index_.at(v));
            }
          }
          const std::string fk = Key(f.predicate, f.args);
          if (facts_.count(fk) || opt_.count(fk)) continue;
          FactInfo& info = opt_[fk];
          info.fact = f;
          info.real = false;
          info.complexity = c;
          info.producer = id;
          opt_index_[f.predicate].push_back(&info);
          opt_order_.push_back(&info);
          changed = true;
        }
      }
    }
  }
  return pruned;
}

bool StreamSolver::Plan(std::vector<GAction>* out) {
  pddl::Problem problem;
  problem.name = "tamp";
  problem.domain_name = domain_.name;
  std::set<int> used;
  auto add_fact = [&](const GFact& f) {
    std::vector<std::string> args;
    for (int a : f.args) {
      used.insert(a);
      args.push_back(objects_[a].name);
    }
    problem.AddInit(f.predicate, std::move(args));
  };
  // in the order the facts were made (not the hash order): the same problem for the same solve
  for (const FactInfo* f : real_order_) {
    if (!f->negated) add_fact(f->fact);
  }
  for (const FactInfo* f : opt_order_) add_fact(f->fact);
  for (const GFact& f : negated_failures_) add_fact(f);
  for (const GFact& f : fluent_init_) add_fact(f);
  std::set<std::string> constants;
  for (const auto& c : domain_.constants) constants.insert(c.name);
  for (int id : used) {
    if (!constants.count(objects_[id].name)) problem.AddObject(objects_[id].name);
  }
  problem.goal = plan_goal_;
  stats_.last_problem_facts = static_cast<int>(problem.init.size());
  ++stats_.searches;
  pddl::Task task = pddl::BuildTask(plan_domain_, problem);
  stats_.search_work += static_cast<double>(task.operators.size());
  if (task.goal_impossible) return false;
  pddl::SearchOptions so = options_.search;
  const double left = options_.time_limit_s - Elapsed();
  so.time_limit_s = std::max(1e-3, left);
  auto search = pddl::MakeSearch(task, so);
  const pddl::SearchStatus found = search->search();
  stats_.search_work += static_cast<double>(search->statistics().evaluated);
  if (found != pddl::SearchStatus::SOLVED) return false;
  out->clear();
  for (int op : search->plan()) {
    const pddl::Operator& o = task.operators[op];
    GAction a{o.action, {}};
    for (const std::string& n : o.args) a.args.push_back(object_index_.at(n));
    out->push_back(std::move(a));
  }
  return true;
}

// ---- condition evaluation over the fluent state and the (real, optionally optimistic) facts

bool StreamSolver::Lookup(const std::string& predicate, const std::vector<int>& args, const Eval& ev) const {
  const std::string k = Key(predicate, args);
  if (fluent_predicates_.count(predicate)) return ev.state->count(k) > 0;
  if (facts_.count(k)) return true;
  auto n = negated_by_predicate_.find(predicate);
  if (n != negated_by_predicate_.end()) {
    if (!ev.use_opt) return false;
    // an evaluated negated test without its fact failed; an unevaluated one is assumed to pass
    // where its domain holds
    const std::vector<int> inputs = NegatedInputs(n->second, args);
    auto it = instance_index_.find(Key(StreamTag(n->second.stream), inputs));
    if (it != instance_index_.end() && instances_[it->second]->calls > 0) return false;
    const StreamDecl& decl = streams_.streams[n->second.stream];
    for (const pddl::Atom& d : decl.domain) {
      std::vector<int> dargs;
      for (const std::string& a : d.args) {
        const auto at = std::find(decl.inputs.begin(), decl.inputs.end(), a);
        dargs.push_back(at != decl.inputs.end() ? inputs[at - decl.inputs.begin()] : Resolve(a, {}));
      }
      if (!Lookup(d.predicate, dargs, ev)) return false;
    }
    if (ev.needed_tests) ev.needed_tests->insert({n->second.stream, inputs});
    return true;
  }
  if (ev.use_opt) {
    auto it = opt_.find(k);
    if (it != opt_.end()) {
      if (ev.needed) ev.needed->insert(it->second.producer);
      return true;
    }
  }
  return false;
}

int StreamSolver::Resolve(const std::string& term, const std::map<std::string, int>& subst) const {
  if (!term.empty() && term[0] == '?') {
    auto it = subst.find(term);
    return it == subst.end() ? -1 : it->second;
  }
  auto it = object_index_.find(term);
  return it == object_index_.end() ? -1 : it->second;
}

bool StreamSolver::ExistsHolds(const std::vector<pddl::TypedName>& vars, const pddl::Condition& body,
                               std::map<std::string, int> subst, const Eval& ev) const {
  std::vector<const pddl::Condition*> lits;
  if (body.kind == pddl::Condition::Kind::kAnd) {
    for (const auto& c : body.children) lits.push_back(&c);
  } else {
    lits.push_back(&body);
  }
  std::vector<std::string> free;
  for (const auto& v : vars) free.push_back(v.name);
  // bind the free variables from positive atoms (static from the fact index, fluents from the state)
  std::function<bool(size_t)> join = [&](size_t k) -> bool {
    if (k == lits.size()) {
      for (const std::string& v : free) {
        if (!subst.count(v)) throw Error("tamp: variable " + v + " is bound by no positive atom");
      }
      for (const pddl::Condition* c : lits) {
        if (!Holds(*c, subst, ev)) return false;
      }
      return true;
    }
    const pddl::Condition& c = *lits[k];
    if (c.kind != pddl::Condition::Kind::kAtom || domain_.FindPredicate(c.atom.predicate) == nullptr) return join(k + 1);
    bool binds = false;
    for (const std::string& a : c.atom.args) binds |= a[0] == '?' && !subst.count(a);
    if (!binds) return join(k + 1);
    bool is_derived = false;
    for (const auto& d : domain_.derived) is_derived |= d.predicate == c.atom.predicate;
    if (is_derived) return join(k + 1);
    std::vector<const GFact*> candidates;
    if (fluent_predicates_.count(c.atom.predicate)) {
      for (const auto& [key, f] : *ev.state) {
        if (f.predicate == c.atom.predicate) candidates.push_back(&f);
      }
    } else {
      auto r = real_index_.find(c.atom.predicate);
      if (r != real_index_.end()) {
        for (const FactInfo* f : r->second) candidates.push_back(&f->fact);
      }
      if (ev.use_opt) {
        auto o = opt_index_.find(c.atom.predicate);
        if (o != opt_index_.end()) {
          for (const FactInfo* f : o->second) candidates.push_back(&f->fact);
        }
      }
    }
    for (const GFact* f : candidates) {
      std::vector<std::string> set_here;
      bool ok = true;
      for (size_t j = 0; j < c.atom.args.size() && ok; ++j) {
        const std::string& a = c.atom.args[j];
        if (a[0] == '?' && !subst.count(a)) {
          subst[a] = f->args[j];
          set_here.push_back(a);
        } else {
          ok = Resolve(a, subst) == f->args[j];
        }
      }
      const bool found = ok && join(k + 1);
      for (const auto& v : set_here) subst.erase(v);
      if (found) return true;
    }
    return false;
  };
  return join(0);
}

bool StreamSolver::Holds(const pddl::Condition& c, const std::map<std::string, int>& subst, const Eval& ev) const {
  using K = pddl::Condition::Kind;
  switch (c.kind) {
    case K::kTrue: return true;
    case K::kEquals: return Resolve(c.atom.args[0], subst) == Resolve(c.atom.args[1], subst);
    case K::kNot: return !Holds(c.children[0], subst, ev);
    case K::kAnd:
      for (const auto& ch : c.children) {
        if (!Holds(ch, subst, ev)) return false;
      }
      return true;
    case K::kOr:
      for (const auto& ch : c.children) {
        if (Holds(ch, subst, ev)) return true;
      }
      return false;
    case K::kImply: return !Holds(c.children[0], subst, ev) || Holds(c.children[1], subst, ev);
    case K::kExists: return ExistsHolds(c.variables, c.children[0], subst, ev);
    case K::kForall: throw Error("tamp: forall conditions are not supported by the stream-plan analysis");
    case K::kAtom: {
      std::vector<int> args;
      for (const std::string& a : c.atom.args) {
        const int id = Resolve(a, subst);
        if (id < 0) return false;
        args.push_back(id);
      }
      for (const auto& d : domain_.derived) {
        if (d.predicate != c.atom.predicate) continue;
        std::map<std::string, int> inner;
        for (size_t i = 0; i < d.parameters.size(); ++i) inner[d.parameters[i].name] = args[i];
        if (d.body.kind == K::kExists) return ExistsHolds(d.body.variables, d.body.children[0], inner, ev);
        return ExistsHolds({}, d.body, inner, ev);
      }
      return Lookup(c.atom.predicate, args, ev);
    }
  }
  return false;
}

const pddl::Action& StreamSolver::FindAction(const std::string& name) const {
  for (const auto& a : domain_.actions) {
    if (a.name == name) return a;
  }
  throw Error("tamp: no action '" + name + "'");
}

void StreamSolver::Apply(const pddl::Effect& e, const std::map<std::string, int>& subst,
                         std::unordered_map<std::string, GFact>& state, bool adds) const {
  using K = pddl::Effect::Kind;
  if (e.kind == K::kAnd) {
    for (const auto& c : e.children) Apply(c, subst, state, adds);
    return;
  }
  if ((e.kind == K::kAdd && adds) || (e.kind == K::kDelete && !adds)) {
    GFact f{e.atom.predicate, {}};
    for (const std::string& a : e.atom.args) f.args.push_back(Resolve(a, subst));
    const std::string k = Key(f.predicate, f.args);
    if (adds) {
      state[k] = f;
    } else {
      state.erase(k);
    }
  }
}

bool StreamSolver::Simulate(const std::vector<GAction>& actions, const Eval& ev_template) const {
  std::unordered_map<std::string, GFact> state;
  for (const GFact& f : fluent_init_) state[Key(f.predicate, f.args)] = f;
  Eval ev = ev_template;
  ev.state = &state;
  for (const GAction& a : actions) {
    const pddl::Action& A = FindAction(a.action);
    std::map<std::string, int> subst;
    for (size_t i = 0; i < A.parameters.size(); ++i) subst[A.parameters[i].name] = a.args[i];
    if (!Holds(A.precondition, subst, ev)) return false;
    Apply(A.effect, subst, state, false);
    Apply(A.effect, subst, state, true);
  }
  return Holds(goal_, {}, ev);
}

std::vector<int> StreamSolver::ExtractStreamPlan(const std::vector<GAction>& actions) {
  std::set<int> needed;
  std::set<std::pair<int, std::vector<int>>> needed_tests;
  Eval ev;
  ev.use_opt = true;
  ev.needed = &needed;
  ev.needed_tests = &needed_tests;
  Simulate(actions, ev);
  for (const auto& [stream, inputs] : needed_tests) needed.insert(InstanceOf(stream, inputs));
  // close over the producers of optimistic inputs
  std::vector<int> work(needed.begin(), needed.end());
  while (!work.empty()) {
    const int i = work.back();
    work.pop_back();
    for (int in : instances_[i]->inputs) {
      const int p = objects_[in].producer;
      if (objects_[in].optimistic && p >= 0 && needed.insert(p).second) work.push_back(p);
    }
  }
  // topological order, cheap streams first among the ready ones (kahn's algorithm)
  std::map<int, int> waiting;               // instance -> producers not yet ordered
  std::map<int, std::vector<int>> consumers;  // producer -> instances that wait for it
  for (int i : needed) {
    std::set<int> producers;
    for (int in : instances_[i]->inputs) {
      if (objects_[in].optimistic && objects_[in].producer >= 0) producers.insert(objects_[in].producer);
    }
    waiting[i] = static_cast<int>(producers.size());
    for (int p : producers) consumers[p].push_back(i);
  }
  using Ready = std::pair<int, int>;  // (cost class, instance)
  std::priority_queue<Ready, std::vector<Ready>, std::greater<Ready>> ready;
  auto cost_class = [&](int i) { return cost_class_[instances_[i]->stream]; };
  for (const auto& [i, n] : waiting) {
    if (n == 0) ready.push({cost_class(i), i});
  }
  std::vector<int> order;
  while (!ready.empty()) {
    const int i = ready.top().second;
    ready.pop();
    order.push_back(i);
    for (int c : consumers[i]) {
      if (--waiting[c] == 0) ready.push({cost_class(c), c});
    }
  }
  return order;  // a cycle cannot happen: producers are made before their consumers
}

bool StreamSolver::ValidateReal(const std::vector<GAction>& actions) const {
  Eval ev;
  ev.use_opt = false;
  return Simulate(actions, ev);
}

bool StreamSolver::TimeUp() const { return options_.time_limit_s > 0 && Elapsed() >= options_.time_limit_s; }

bool StreamSolver::WorkUp() const {
  return options_.work_limit > 0 && stats_.search_work + stats_.sample_work >= options_.work_limit;
}

double StreamSolver::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

Status StreamSolver::initialize() {
  start_ = std::chrono::steady_clock::now();
  initialized_ = true;
  status_ = Status::IN_PROGRESS;
  return status_;
}

Status StreamSolver::ProcessBinding() {
  Binding b = queue_.top();
  queue_.pop();
  // a binding runs down its stream plan while each stream gives exactly one result and is done
  // (tests, ik, motions); it branches into the queue where a stream gives several or may give more
  while (true) {
    ++stats_.bindings_processed;
    last_binding_ = b;
    const Skeleton& skel = skeletons_[b.skeleton];
    if (b.index == static_cast<int>(skel.stream_plan.size())) {
      std::vector<GAction> real = skel.actions;
      for (GAction& a : real) {
        for (int& id : a.args) {
          if (!objects_[id].optimistic) continue;
          auto it = b.mapping.find(id);
          if (it == b.mapping.end()) return Status::IN_PROGRESS;  // an object no stream plan bound
          id = it->second;
        }
      }
      if (ValidateReal(real)) {
        plan_ = std::move(real);
        return Status::SOLVED;
      }
      return Status::IN_PROGRESS;
    }
    const int opt_id = skel.stream_plan[b.index];
    std::vector<int> inputs = instances_[opt_id]->inputs;
    for (int& id : inputs) {
      if (!objects_[id].optimistic) continue;
      auto it = b.mapping.find(id);
      if (it == b.mapping.end()) return Status::IN_PROGRESS;  // its producer failed in this binding
      id = it->second;
    }
    const int ri = InstanceOf(instances_[opt_id]->stream, inputs);
    // the plan used this instance's optimistic facts although it had results: they stand for a
    // result still to come, so the results so far are not this binding's
    if (ri == opt_id && b.consumed == 0 && !b.fresh_call_done) {
      b.consumed = instances_[ri]->results.size();
      b.fresh_call_done = true;
    }
    if (instances_[ri]->results.size() <= b.consumed && !instances_[ri]->exhausted) Evaluate(ri);
    const Instance& inst = *instances_[ri];
    const std::vector<int> outs = instances_[opt_id]->opt_outputs;
    std::vector<Binding> children;
    for (size_t k = b.consumed; k < inst.results.size(); ++k) {
      Binding child;
      child.skeleton = b.skeleton;
      child.index = b.index + 1;
      child.mapping = b.mapping;
      for (size_t j = 0; j < outs.size(); ++j) child.mapping[outs[j]] = inst.results[k][j];
      child.visits = b.visits;
      child.order = binding_order_++;
      child.fresh_call_done = false;
      children.push_back(std::move(child));
    }
    b.consumed = inst.results.size();
    if (children.size() == 1 && inst.exhausted) {
      b = std::move(children[0]);
      continue;
    }
    for (Binding& c : children) queue_.push(std::move(c));
    if (!inst.exhausted) {
      ++b.visits;
      queue_.push(std::move(b));
    }
    return Status::IN_PROGRESS;
  }
}

Status StreamSolver::AdaptiveStep() {
  const bool can_search = !search_exhausted_ || new_facts_;
  // fresh bindings share time with search; bindings that want another call of a stream wait
  // until planning has nothing new to try
  const bool fresh = !queue_.empty() && queue_.top().visits == 0;
  // eager evaluations during instantiation count as search work: what the split weighs is the
  // sampling of bindings against the rest
  const bool sample = !queue_.empty() &&
                      (!can_search || (fresh && stats_.sample_work <= options_.search_sample_ratio * stats_.search_work));
  if (sample) {
    const auto t0 = std::chrono::steady_clock::now();
    const double w0 = stream_work_;
    const Status s = ProcessBinding();
    stats_.sample_work += stream_work_ - w0;
    stats_.sample_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  }
  if (!can_search) return Status::FAILED;  // nothing to sample and nothing new to plan with
  const auto t0 = std::chrono::steady_clock::now();
  const double w0 = stream_work_;
  const bool pruned = Instantiate(complexity_);
  stats_.search_work += stream_work_ - w0;  // eager evaluations
  new_facts_ = false;  // what the instantiation found, this search has
  std::vector<GAction> actions;
  const bool found = Plan(&actions);
  stats_.search_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (found) {
    Skeleton skel{actions, ExtractStreamPlan(actions)};
    skeletons_.push_back(std::move(skel));
    ++stats_.skeletons;
    Binding b;
    b.skeleton = static_cast<int>(skeletons_.size()) - 1;
    b.order = binding_order_++;
    queue_.push(std::move(b));
    search_exhausted_ = false;
    return Status::IN_PROGRESS;
  }
  ++stats_.failed_searches;
  if (TimeUp()) return Status::TIMEOUT;
  if (deferred_skipped_ && !include_deferred_) {
    // nothing without the costly fallbacks: plan with them from now on
    include_deferred_ = true;
    return Status::IN_PROGRESS;
  }
  if (pruned) {
    ++complexity_;
    stats_.complexity_limit = complexity_;
    return Status::IN_PROGRESS;
  }
  search_exhausted_ = true;
  if (queue_.empty() && !new_facts_) return Status::FAILED;
  return Status::IN_PROGRESS;
}

Status StreamSolver::IncrementalStep() {
  // evaluate every instance over real facts at most level_ + 1 times, to a fixpoint
  bool evaluated = false;
  bool changed = true;
  while (changed) {
    changed = false;
    for (int si = 0; si < static_cast<int>(streams_.streams.size()); ++si) {
      for (const auto& [inputs, cx] : Candidates(si, false)) {
        const int id = InstanceOf(si, inputs);
        if (instances_[id]->exhausted || instances_[id]->calls > level_) continue;
        Evaluate(id);
        evaluated = changed = true;
        if (TimeUp()) return Status::TIMEOUT;
      }
    }
  }
  stats_.sample_s = Elapsed() - stats_.search_s;
  opt_.clear();
  opt_index_.clear();
  opt_order_.clear();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<GAction> actions;
  const bool found = Plan(&actions);
  stats_.search_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (found && ValidateReal(actions)) {
    plan_ = std::move(actions);
    skeletons_.push_back({plan_, {}});
    return Status::SOLVED;
  }
  ++stats_.failed_searches;
  if (TimeUp()) return Status::TIMEOUT;
  if (!evaluated) return Status::FAILED;
  ++level_;
  stats_.complexity_limit = level_;
  return Status::IN_PROGRESS;
}

Status StreamSolver::step() {
  if (!initialized_) initialize();
  if (status_ != Status::IN_PROGRESS) return status_;
  ++stats_.iterations;
  // the counted budget is checked between steps only, so where it stops does not depend on time
  if (WorkUp()) {
    status_ = Status::TIMEOUT;
    stats_.work_capped = true;
  } else if (TimeUp()) {
    status_ = Status::TIMEOUT;
  } else {
    status_ = options_.algorithm == Algorithm::kAdaptive ? AdaptiveStep() : IncrementalStep();
    if (status_ == Status::IN_PROGRESS && TimeUp()) status_ = Status::TIMEOUT;
  }
  // every other TIMEOUT is the wall clock's (the steps' own checks, the ompl fallback's deadline)
  if (status_ == Status::TIMEOUT && !stats_.work_capped) stats_.wall_capped = true;
  stats_.total_s = Elapsed();
  return status_;
}

Status StreamSolver::solve() {
  if (!initialized_) initialize();
  while (step() == Status::IN_PROGRESS) {
  }
  return status_;
}

std::string StreamSolver::FormatAction(const GAction& a) const {
  std::string s = "(" + a.action;
  for (int id : a.args) s += " " + objects_[id].name;
  return s + ")";
}

std::vector<std::string> StreamSolver::optimistic_plan() const {
  std::vector<std::string> out;
  if (skeletons_.empty()) return out;
  for (const GAction& a : skeletons_.back().actions) out.push_back(FormatAction(a));
  return out;
}

std::vector<std::string> StreamSolver::stream_plan() const {
  std::vector<std::string> out;
  if (skeletons_.empty()) return out;
  for (int i : skeletons_.back().stream_plan) {
    const Instance& inst = *instances_[i];
    std::string s = "(" + streams_.streams[inst.stream].name;
    for (int id : inst.inputs) s += " " + objects_[id].name;
    s += ") ->";
    for (int id : inst.opt_outputs) s += " " + objects_[id].name;
    out.push_back(s);
  }
  return out;
}

std::vector<std::string> StreamSolver::bindings() const {
  std::vector<std::string> out;
  for (const auto& [from, to] : last_binding_.mapping) out.push_back(objects_[from].name + " -> " + objects_[to].name);
  return out;
}

}  // namespace pushtamp::tamp
