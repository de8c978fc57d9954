#include "engine/tamp/stream.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/common/error.h"
#include "engine/pddl/parser.h"

namespace pushtamp::tamp {

namespace {

// a small s-expression tree with source locations
struct SExpr {
  bool is_list = false;
  std::string word;  // lowercased
  std::vector<SExpr> items;
  int line = 1, column = 1;
};

std::string Describe(const SExpr& e) { return e.is_list ? "'('" : "'" + e.word + "'"; }

SExpr ReadTree(const std::string& text, const std::string& file) {
  size_t i = 0;
  int line = 1, col = 1;
  auto advance = [&]() {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
    ++i;
  };
  auto skip = [&]() {
    while (i < text.size()) {
      if (std::isspace(static_cast<unsigned char>(text[i]))) {
        advance();
      } else if (text[i] == ';') {
        while (i < text.size() && text[i] != '\n') advance();
      } else {
        break;
      }
    }
  };
  std::vector<SExpr> stack;
  SExpr root;
  bool have_root = false;
  skip();
  if (i >= text.size()) throw pddl::ParseError(file, line, col, "expected '(', found end of file");
  while (i < text.size()) {
    const char c = text[i];
    if (c == '(') {
      SExpr e;
      e.is_list = true;
      e.line = line;
      e.column = col;
      stack.push_back(std::move(e));
      advance();
    } else if (c == ')') {
      if (stack.empty()) throw pddl::ParseError(file, line, col, "expected end of file, found ')'");
      SExpr done = std::move(stack.back());
      stack.pop_back();
      advance();
      if (stack.empty()) {
        if (have_root) throw pddl::ParseError(file, done.line, done.column, "expected end of file, found '('");
        root = std::move(done);
        have_root = true;
      } else {
        stack.back().items.push_back(std::move(done));
      }
    } else {
      SExpr w;
      w.line = line;
      w.column = col;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i])) && text[i] != '(' &&
             text[i] != ')' && text[i] != ';') {
        const char ch = text[i];
        if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_' || ch == '?' || ch == ':' ||
              ch == '=' || ch == '.')) {
          throw pddl::ParseError(file, line, col, std::string("expected a name, found '") + ch + "'");
        }
        w.word.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
        advance();
      }
      if (stack.empty()) throw pddl::ParseError(file, w.line, w.column, "expected '(', found " + Describe(w));
      stack.back().items.push_back(std::move(w));
    }
    skip();
  }
  if (!stack.empty()) {
    throw pddl::ParseError(file, line, col, "expected ')', found end of file (the '(' at " +
                                               std::to_string(stack.back().line) + ":" +
                                               std::to_string(stack.back().column) + " is not closed)");
  }
  return root;
}

[[noreturn]] void Fail(const std::string& file, const SExpr& at, const std::string& msg) {
  throw pddl::ParseError(file, at.line, at.column, msg);
}

std::vector<std::string> ReadVariables(const std::string& file, const SExpr& e) {
  if (!e.is_list) Fail(file, e, "expected a list of variables, found " + Describe(e));
  std::vector<std::string> out;
  for (const SExpr& v : e.items) {
    if (v.is_list || v.word.empty() || v.word[0] != '?') Fail(file, v, "expected a variable '?x', found " + Describe(v));
    if (std::find(out.begin(), out.end(), v.word) != out.end()) Fail(file, v, "variable " + v.word + " given twice");
    out.push_back(v.word);
  }
  return out;
}

pddl::Atom ReadAtom(const std::string& file, const SExpr& e) {
  if (!e.is_list || e.items.empty() || e.items[0].is_list) Fail(file, e, "expected an atom '(pred ?x ...)', found " + Describe(e));
  pddl::Atom a;
  a.predicate = e.items[0].word;
  if (a.predicate == "and" || a.predicate == "not" || a.predicate == "or") {
    Fail(file, e, "expected an atom, found '" + a.predicate + "'");
  }
  for (size_t k = 1; k < e.items.size(); ++k) {
    if (e.items[k].is_list) Fail(file, e.items[k], "expected an argument, found '('");
    a.args.push_back(e.items[k].word);
  }
  a.where = {e.line, e.column};
  return a;
}

// (and atom...) or a single atom or ()
std::vector<pddl::Atom> ReadConjunction(const std::string& file, const SExpr& e) {
  if (!e.is_list) Fail(file, e, "expected an atom or (and ...), found " + Describe(e));
  if (e.items.empty()) return {};
  if (!e.items[0].is_list && e.items[0].word == "and") {
    std::vector<pddl::Atom> out;
    for (size_t k = 1; k < e.items.size(); ++k) out.push_back(ReadAtom(file, e.items[k]));
    return out;
  }
  return {ReadAtom(file, e)};
}

StreamDecl ReadStream(const std::string& file, const SExpr& e) {
  StreamDecl s;
  s.where = {e.line, e.column};
  if (e.items.size() < 2 || e.items[1].is_list) Fail(file, e, "expected a stream name after :stream");
  s.name = e.items[1].word;
  std::set<std::string> seen;
  for (size_t k = 2; k < e.items.size(); k += 2) {
    const SExpr& key = e.items[k];
    if (key.is_list || key.word.empty() || key.word[0] != ':') {
      Fail(file, key, "expected :inputs, :domain, :outputs or :certified, found " + Describe(key));
    }
    if (k + 1 >= e.items.size()) Fail(file, key, "expected a value after " + key.word + ", found ')'");
    if (!seen.insert(key.word).second) Fail(file, key, key.word + " given twice in stream " + s.name);
    const SExpr& val = e.items[k + 1];
    if (key.word == ":inputs") {
      s.inputs = ReadVariables(file, val);
    } else if (key.word == ":outputs") {
      s.outputs = ReadVariables(file, val);
    } else if (key.word == ":domain") {
      s.domain = ReadConjunction(file, val);
    } else if (key.word == ":certified") {
      s.certified = ReadConjunction(file, val);
    } else {
      Fail(file, key, "expected :inputs, :domain, :outputs or :certified, found '" + key.word + "'");
    }
  }
  if (!seen.count(":inputs")) Fail(file, e, "stream " + s.name + " has no :inputs");
  if (!seen.count(":certified")) Fail(file, e, "stream " + s.name + " has no :certified");
  // variables: domain over inputs, certified over inputs and outputs
  const std::set<std::string> in(s.inputs.begin(), s.inputs.end());
  std::set<std::string> all = in;
  for (const std::string& o : s.outputs) {
    if (in.count(o)) Fail(file, e, "stream " + s.name + ": " + o + " is both an input and an output");
    all.insert(o);
  }
  for (const pddl::Atom& a : s.domain) {
    for (const std::string& v : a.args) {
      if (!v.empty() && v[0] == '?' && !in.count(v)) {
        throw pddl::ParseError(file, a.where.line, a.where.column,
                               "stream " + s.name + ": domain variable " + v + " is not an input");
      }
    }
  }
  for (const pddl::Atom& a : s.certified) {
    for (const std::string& v : a.args) {
      if (!v.empty() && v[0] == '?' && !all.count(v)) {
        throw pddl::ParseError(file, a.where.line, a.where.column,
                               "stream " + s.name + ": certified variable " + v + " is neither input nor output");
      }
    }
  }
  for (const std::string& v : s.inputs) {
    bool used = false;
    for (const pddl::Atom& a : s.domain) used |= std::count(a.args.begin(), a.args.end(), v) > 0;
    if (!used) Fail(file, e, "stream " + s.name + ": input " + v + " appears in no :domain fact");
  }
  return s;
}

StreamDecl ReadFunction(const std::string& file, const SExpr& e) {
  // (:function (name ?x ...) domain)
  if (e.items.size() != 3) Fail(file, e, "expected (:function (name ?x ...) domain)");
  const pddl::Atom head = ReadAtom(file, e.items[1]);
  StreamDecl f;
  f.is_function = true;
  f.name = head.predicate;
  f.inputs = head.args;
  f.domain = ReadConjunction(file, e.items[2]);
  f.where = {e.line, e.column};
  return f;
}

}  // namespace

StreamFile ParseStreams(const std::string& text, const std::string& file) {
  const SExpr root = ReadTree(text, file);
  if (root.items.size() < 2 || root.items[0].is_list || root.items[0].word != "define") {
    Fail(file, root, "expected (define (stream NAME) ...)");
  }
  const SExpr& head = root.items[1];
  if (!head.is_list || head.items.size() != 2 || head.items[0].word != "stream" || head.items[1].is_list) {
    Fail(file, head, "expected (stream NAME), found " + Describe(head));
  }
  StreamFile out;
  out.name = head.items[1].word;
  out.file = file;
  std::set<std::string> names;
  for (size_t k = 2; k < root.items.size(); ++k) {
    const SExpr& s = root.items[k];
    if (!s.is_list || s.items.empty() || s.items[0].is_list) Fail(file, s, "expected (:stream ...) or (:function ...)");
    if (s.items[0].word == ":stream") {
      StreamDecl d = ReadStream(file, s);
      if (!names.insert(d.name).second) Fail(file, s, "stream " + d.name + " defined twice");
      out.streams.push_back(std::move(d));
    } else if (s.items[0].word == ":function") {
      out.functions.push_back(ReadFunction(file, s));
    } else {
      Fail(file, s.items[0], "expected :stream or :function, found '" + s.items[0].word + "'");
    }
  }
  return out;
}

StreamFile ParseStreamFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "cannot open the stream file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseStreams(ss.str(), path.string());
}

void CheckStreams(const StreamFile& streams, const pddl::Domain& domain) {
  auto check = [&](const StreamDecl& s, const pddl::Atom& a) {
    const pddl::PredicateDecl* p = domain.FindPredicate(a.predicate);
    if (!p) {
      throw pddl::ParseError(streams.file, a.where.line, a.where.column,
                             "stream " + s.name + ": predicate '" + a.predicate + "' is not declared in domain " +
                                 domain.name);
    }
    if (p->parameters.size() != a.args.size()) {
      throw pddl::ParseError(streams.file, a.where.line, a.where.column,
                             "stream " + s.name + ": '" + a.predicate + "' takes " +
                                 std::to_string(p->parameters.size()) + " arguments, found " +
                                 std::to_string(a.args.size()));
    }
  };
  for (const StreamDecl& s : streams.streams) {
    for (const auto& a : s.domain) check(s, a);
    for (const auto& a : s.certified) check(s, a);
  }
  for (const StreamDecl& f : streams.functions) {
    for (const auto& a : f.domain) check(f, a);
  }
}

void CheckBindings(const StreamFile& streams, const StreamRegistry& registry) {
  for (const StreamDecl& s : streams.streams) {
    if (!registry.count(s.name)) {
      throw FileError(streams.file,
                      "line " + std::to_string(s.where.line) + ": stream '" + s.name + "' has no implementation",
                      s.where.line);
    }
  }
}

namespace {

class Once : public Generator {
 public:
  explicit Once(std::function<std::vector<std::vector<ValuePtr>>()> fn) : fn_(std::move(fn)) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    if (done_) return {};
    done_ = true;
    return fn_();
  }
  bool exhausted() const override { return done_; }

 private:
  std::function<std::vector<std::vector<ValuePtr>>()> fn_;
  bool done_ = false;
};

class List : public Generator {
 public:
  List(std::vector<std::vector<ValuePtr>> items, int per_call) : items_(std::move(items)), per_call_(per_call) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    std::vector<std::vector<ValuePtr>> out;
    while (next_ < items_.size() && static_cast<int>(out.size()) < per_call_) out.push_back(items_[next_++]);
    return out;
  }
  bool exhausted() const override { return next_ >= items_.size(); }

 private:
  std::vector<std::vector<ValuePtr>> items_;
  size_t next_ = 0;
  int per_call_;
};

class Fallback : public Generator {
 public:
  using Fn = std::function<std::vector<std::vector<ValuePtr>>()>;
  Fallback(Fn cheap, Fn costly) : cheap_(std::move(cheap)), costly_(std::move(costly)) {}
  std::vector<std::vector<ValuePtr>> Next() override {
    if (calls_ >= 2) return {};
    auto out = ++calls_ == 1 ? cheap_() : costly_();
    if (!out.empty()) calls_ = 2;
    return out;
  }
  bool exhausted() const override { return calls_ >= 2; }
  bool deferred() const override { return calls_ == 1; }

 private:
  Fn cheap_, costly_;
  int calls_ = 0;
};

}  // namespace

std::unique_ptr<Generator> FallbackGenerator(std::function<std::vector<std::vector<ValuePtr>>()> cheap,
                                             std::function<std::vector<std::vector<ValuePtr>>()> costly) {
  return std::make_unique<Fallback>(std::move(cheap), std::move(costly));
}

std::unique_ptr<Generator> OnceGenerator(std::function<std::vector<std::vector<ValuePtr>>()> fn) {
  return std::make_unique<Once>(std::move(fn));
}
std::unique_ptr<Generator> ListGenerator(std::vector<std::vector<ValuePtr>> items, int per_call) {
  return std::make_unique<List>(std::move(items), std::max(1, per_call));
}
std::unique_ptr<Generator> TestGenerator(std::function<bool()> fn) {
  return OnceGenerator([fn = std::move(fn)]() -> std::vector<std::vector<ValuePtr>> {
    if (fn()) return {{}};
    return {};
  });
}

}  // namespace pushtamp::tamp
