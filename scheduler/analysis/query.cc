#include "scheduler/analysis/query.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <nlohmann/json.hpp>

#include "scheduler/analysis/aggregate.h"
#include "scheduler/results/atomic_file.h"
#include "scheduler/input/case_id.h"
#include "scheduler/sweep/manifest.h"
#include "scheduler/results/run_file_reader.h"
#include "scheduler/sweep/sweep_runner.h"

namespace openkrash {

namespace {

using json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kRerunDamaged = " (run the sweep again: it moves the file to DIR/damaged/ and reruns the case)";

bool FileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string ColumnList(const h5::Table& t) {
  std::string s;
  for (const h5::Column& c : t.columns) s += (s.empty() ? "" : ", ") + c.name;
  return s;
}

// --- the --where tokenizer and parser -----------------------------------------

struct Token {
  enum Kind { kEnd, kIdent, kNumber, kText, kOp, kLParen, kRParen, kAnd, kOr, kNot } kind;
  std::string text;
  double number = 0;
  size_t pos = 0;  // 1-based column in the expression
};

bool IdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_' || c == '/'; }
bool IdentChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || c == '.' || c == ':' || c == '-';
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::vector<Token> Tokenize(const std::string& s) {
  std::vector<Token> out;
  size_t i = 0;
  auto err = [&](const std::string& msg) {
    throw QueryError("--where: " + msg + " at position " + std::to_string(i + 1) + " of \"" + s + "\"");
  };
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    Token t{Token::kEnd, "", 0, i + 1};
    const bool digit_next = i + 1 < s.size() && (std::isdigit(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '.');
    if (std::isdigit(static_cast<unsigned char>(c)) || ((c == '.' || c == '-' || c == '+') && digit_next)) {
      char* end = nullptr;
      t.number = std::strtod(s.c_str() + i, &end);
      const size_t n = static_cast<size_t>(end - (s.c_str() + i));
      if (n == 0) err("bad number");
      t.kind = Token::kNumber;
      t.text = s.substr(i, n);
      i += n;
      if (i < s.size() && IdentChar(s[i]) && s[i] != '-') err("bad number '" + t.text + s[i] + "...'");
    } else if (IdentStart(c)) {
      size_t j = i;
      while (j < s.size() && IdentChar(s[j])) ++j;
      t.text = s.substr(i, j - i);
      const std::string low = Lower(t.text);
      t.kind = low == "and" ? Token::kAnd : low == "or" ? Token::kOr : low == "not" ? Token::kNot : Token::kIdent;
      if (t.kind == Token::kIdent && (low == "nan" || low == "inf")) {
        t.kind = Token::kNumber;
        t.number = low == "nan" ? kNaN : std::numeric_limits<double>::infinity();
      }
      i = j;
    } else if (c == '"' || c == '\'') {
      const size_t j = s.find(c, i + 1);
      if (j == std::string::npos) err("unterminated text");
      t.kind = Token::kText;
      t.text = s.substr(i + 1, j - i - 1);
      i = j + 1;
    } else if (c == '(' || c == ')') {
      t.kind = c == '(' ? Token::kLParen : Token::kRParen;
      t.text = std::string(1, c);
      ++i;
    } else if (s.compare(i, 2, "&&") == 0 || s.compare(i, 2, "||") == 0) {
      t.kind = c == '&' ? Token::kAnd : Token::kOr;
      t.text = s.substr(i, 2);
      i += 2;
    } else if (s.compare(i, 2, "<=") == 0 || s.compare(i, 2, ">=") == 0 || s.compare(i, 2, "==") == 0 ||
               s.compare(i, 2, "!=") == 0) {
      t.kind = Token::kOp;
      t.text = s.substr(i, 2);
      i += 2;
    } else if (c == '<' || c == '>') {
      t.kind = Token::kOp;
      t.text = std::string(1, c);
      ++i;
    } else if (c == '!') {
      t.kind = Token::kNot;
      t.text = "!";
      ++i;
    } else if (c == '=') {
      err("'=' is not an operator (use '==')");
    } else {
      err(std::string("unexpected character '") + c + "'");
    }
    out.push_back(std::move(t));
  }
  out.push_back({Token::kEnd, "", 0, s.size() + 1});
  return out;
}

class Parser {
 public:
  Parser(const std::string& expr, const h5::Table& t, std::vector<RowFilter::Node>* nodes)
      : expr_(expr), table_(t), nodes_(nodes), toks_(Tokenize(expr)) {}

  int ParseAll() {
    const int root = ParseOr();
    if (Peek().kind != Token::kEnd) Fail("unexpected '" + Peek().text + "'", Peek());
    return root;
  }

 private:
  const Token& Peek() const { return toks_[i_]; }
  const Token& Next() { return toks_[i_++]; }
  [[noreturn]] void Fail(const std::string& msg, const Token& t) const {
    throw QueryError("--where: " + msg + (t.kind == Token::kEnd ? " at the end" : " at position " + std::to_string(t.pos)) +
                     " of \"" + expr_ + "\"");
  }
  int Add(RowFilter::Node n) {
    nodes_->push_back(std::move(n));
    return static_cast<int>(nodes_->size()) - 1;
  }
  // operand (op operand)*, left-associative: `or` over `and` over unary.
  template <class Operand>
  int ParseChain(Token::Kind op, decltype(RowFilter::Node::kind) kind, Operand operand) {
    int a = operand();
    while (Peek().kind == op) {
      Next();
      const int b = operand();
      RowFilter::Node n;
      n.kind = kind;
      n.a = a, n.b = b;
      a = Add(std::move(n));
    }
    return a;
  }
  int ParseOr() {
    return ParseChain(Token::kOr, RowFilter::Node::kOr, [this] { return ParseAnd(); });
  }
  int ParseAnd() {
    return ParseChain(Token::kAnd, RowFilter::Node::kAnd, [this] { return ParseUnary(); });
  }
  int ParseUnary() {
    const Token& t = Peek();
    if (t.kind == Token::kNot) {
      Next();
      RowFilter::Node n;
      n.kind = RowFilter::Node::kNot;
      n.a = ParseUnary();
      return Add(std::move(n));
    }
    if (t.kind == Token::kLParen) {
      Next();
      const int a = ParseOr();
      if (Peek().kind != Token::kRParen) Fail("expected ')'", Peek());
      Next();
      return a;
    }
    return ParseComparison();
  }
  RowFilter::Operand ParseOperand() {
    const Token& t = Next();
    RowFilter::Operand o;
    switch (t.kind) {
      case Token::kNumber:
        o.number = t.number;
        return o;
      case Token::kText:
        o.text = t.text;
        o.is_text = true;
        return o;
      case Token::kIdent: {
        o.column = table_.Find(t.text);
        if (o.column < 0)
          throw QueryError("--where: unknown column '" + t.text + "' (columns: " + ColumnList(table_) + ")");
        o.is_text = table_.columns[o.column].type == h5::Column::kString;
        return o;
      }
      default:
        Fail(t.kind == Token::kEnd ? "expected a column or a number" : "expected a column or a number, got '" + t.text + "'",
             t);
    }
  }
  int ParseComparison() {
    const Token& first = Peek();
    RowFilter::Node n;
      n.kind = RowFilter::Node::kCmp;
    n.lhs = ParseOperand();
    if (Peek().kind != Token::kOp) Fail("expected a comparison (<, <=, >, >=, ==, !=) after '" + first.text + "'", Peek());
    n.op = Next().text;
    const Token& second = Peek();
    n.rhs = ParseOperand();
    if (n.lhs.is_text != n.rhs.is_text) {
      const RowFilter::Operand& col = n.lhs.column >= 0 ? n.lhs : n.rhs;
      const std::string name = col.column >= 0 ? table_.columns[col.column].name : first.text;
      if (col.is_text)
        throw QueryError("--where: column '" + name + "' holds text: compare it with quoted text, e.g. " + name +
                         " == \"finished\"");
      throw QueryError("--where: column '" + name + "' holds numbers: compare it with a number, not '" +
                       (col.column == n.lhs.column ? second.text : first.text) + "'");
    }
    return Add(std::move(n));
  }

  const std::string& expr_;
  const h5::Table& table_;
  std::vector<RowFilter::Node>* nodes_;
  std::vector<Token> toks_;
  size_t i_ = 0;
};

template <typename T>
bool Compare(const std::string& op, const T& a, const T& b) {
  if (op == "<") return a < b;
  if (op == "<=") return a <= b;
  if (op == ">") return a > b;
  if (op == ">=") return a >= b;
  if (op == "==") return a == b;
  return a != b;
}

// --- printing ----------------------------------------------------------------

std::string Cell(const h5::Column& c, size_t r, Format f) {
  switch (c.type) {
    case h5::Column::kString:
      return c.s[r];
    case h5::Column::kInt64:
      return std::to_string(c.i[r]);
    case h5::Column::kFloat64: {
      const double v = c.f[r];
      if (std::isnan(v)) return "nan";
      if (f != Format::kTable) return FormatShortest(v);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", v);
      return buf;
    }
  }
  return "";
}

std::string CsvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

json JsonCell(const h5::Column& c, size_t r) {
  switch (c.type) {
    case h5::Column::kString:
      return c.s[r];
    case h5::Column::kInt64:
      return c.i[r];
    case h5::Column::kFloat64:
      return std::isfinite(c.f[r]) ? json(c.f[r]) : json(nullptr);
  }
  return nullptr;
}

json TableJson(const h5::Table& t) {
  json rows = json::array();
  for (size_t r = 0; r < t.rows; ++r) {
    json o = json::object();
    for (const h5::Column& c : t.columns) o[c.name] = JsonCell(c, r);
    rows.push_back(std::move(o));
  }
  return rows;
}

h5::Column TextColumn(std::string name, std::vector<std::string> values) {
  h5::Column c;
  c.name = std::move(name);
  c.type = h5::Column::kString;
  c.s = std::move(values);
  return c;
}

// --- sub-commands --------------------------------------------------------------

// The run file of a finished case, or a QueryError saying why there is none.
std::string CaseRunFile(const std::string& dir, CaseLayout layout, const std::string& id) {
  const std::string run = CaseRunPath(dir, layout, id);
  if (FileExists(run)) return run;
  if (FileExists(CaseFailPath(dir, layout, id))) {
    std::optional<CaseResult> r;
    try {
      r = ReadCaseResult(dir, layout, id);
    } catch (const DamagedCaseFile& e) {
      throw DamagedCaseFile("case " + id + ": damaged: " + std::string(e.what()) + kRerunDamaged);
    }
    throw QueryError("case " + id + ": " + r->status + ", no run file: " + r->message);
  }
  throw QueryError("case: no finished case '" + id + "' in " + dir + "/cases");
}

// The case's run file, opened and checked (CheckRunFile): a damaged one is
// an error of its own, exit 1, that says how to repair it.
h5::File OpenCaseFile(const std::string& dir, CaseLayout layout, const std::string& id) {
  const std::string run = CaseRunFile(dir, layout, id);
  std::string why;
  try {
    h5::File f = h5::File::OpenReadOnly(run);
    why = CheckRunFile(f, id, FileCheck::kQuick);
    if (why.empty()) return f;
  } catch (const h5::Error& e) {
    throw DamagedCaseFile("case " + id + ": damaged: " + std::string(e.what()) + kRerunDamaged);
  }
  throw DamagedCaseFile("case " + id + ": damaged: " + run + ": " + why + kRerunDamaged);
}

int QueryCase(const QueryArgs& a, Format fmt, std::ostream& out) {
  if (a.id.empty()) throw QueryError("case: give a case id: openkrash query DIR case ID [--channel PATH]");
  if (!a.channel.empty()) {
    PrintTable(CaseChannelTable(a.dir, a.id, a.channel), fmt, out, a.units_row);
    return 0;
  }
  const h5::File f = OpenCaseFile(a.dir, ReadCaseLayout(a.dir), a.id);
  // Parameters, status and every metric.
  std::vector<std::string> names, values, units;
  auto add = [&](std::string n, std::string v, std::string u) {
    names.push_back(std::move(n));
    values.push_back(std::move(v));
    units.push_back(std::move(u));
  };
  json params = json::object(), metrics = json::object(), unit_map = json::object();
  if (f.HasAttr("/", "parameters")) params = json::parse(f.ReadAttrString("/", "parameters"));
  const RunFileMetrics rm = ReadRunMetrics(f);
  add("id", a.id, "");
  add("status", rm.status, "");
  if (!rm.message.empty()) add("message", rm.message.substr(0, rm.message.find('\n')), "");
  for (auto it = params.begin(); it != params.end(); ++it)
    add(it.key(), it->is_number() ? FormatShortest(it->get<double>()) : it->dump(), "");
  for (const auto& [name, v] : rm.metrics) {
    const auto u = rm.units.find(name);
    const std::string unit = u == rm.units.end() ? "" : u->second;
    metrics[name] = std::isfinite(v) ? json(v) : json(nullptr);
    unit_map[name] = unit;
    char buf[32];
    std::snprintf(buf, sizeof buf, fmt == Format::kTable ? "%.6g" : "%.17g", v);
    add(name, buf, unit);
  }
  if (fmt == Format::kJson) {
    json o = {{"id", a.id},           {"status", rm.status}, {"message", rm.message},
              {"parameters", params}, {"metrics", metrics},  {"units", unit_map}};
    out << o.dump(2) << "\n";
    return 0;
  }
  h5::Table t;
  t.rows = names.size();
  t.columns = {TextColumn("name", names), TextColumn("value", values), TextColumn("units", units)};
  PrintTable(t, fmt, out, a.units_row);
  return 0;
}

int QueryStack(const QueryArgs& a, Format fmt, std::ostream& out, std::ostream* warnings) {
  if (a.channel.empty())
    throw QueryError("stack: give --channel, e.g. openkrash query DIR stack --channel masses/floor_C/accelerometer");
  if (fmt == Format::kJson || (fmt == Format::kTable && a.output.empty()))
    throw QueryError("stack: give -o FILE.h5, or --format csv to print it");
  const StackedChannel st = StackChannel(a.dir, a.channel, a.where, warnings);
  if (fmt == Format::kCsv && a.output.empty()) {
    PrintTable(StackTable(st), Format::kCsv, out, a.units_row);
    return 0;
  }
  WriteStackFile(st, a.output);
  out << a.output << ": " << st.cases.size() << " cases x " << st.time.size() << " times x " << st.width
      << " of " << st.path << "\n";
  return 0;
}

}  // namespace

h5::Table CaseChannelTable(const std::string& dir, const std::string& id, const std::string& channel) {
  const h5::File f = OpenCaseFile(dir, ReadCaseLayout(dir), id);
  ChannelSeries cs;
  try {
    cs = ReadChannelSeries(f, channel);
  } catch (const ChannelError& e) {
    throw QueryError("--channel: case " + id + ": " + e.what());
  }
  const std::string leaf = channel.substr(channel.rfind('/') + 1);
  h5::Table t;
  t.rows = cs.time.size();
  h5::Column tc;
  tc.name = "time";
  tc.f = cs.time;
  tc.units = "s";
  t.columns.push_back(std::move(tc));
  for (size_t k = 0; k < cs.width; ++k) {
    h5::Column c;
    c.name = cs.width == 1 ? leaf : leaf + "." + cs.components[k];
    c.units = cs.units;
    c.f.resize(cs.time.size());
    for (size_t r = 0; r < cs.time.size(); ++r) c.f[r] = cs.values[r * cs.width + k];
    t.columns.push_back(std::move(c));
  }
  return t;
}

StackedChannel StackChannel(const std::string& dir, const std::string& channel, const std::string& where,
                            std::ostream* warnings) {
  const h5::Table cases = FilterTable(LoadCasesTable(dir, warnings), where, {"all"});
  StackedChannel st;
  st.path = channel;
  const int id_col = cases.Find("id");
  const std::optional<Manifest> m = ReadManifest(dir);
  if (m) st.parameter_names = m->parameter_names;
  const CaseLayout layout = m ? m->case_layout : CaseLayout::kFlat;
  std::vector<ChannelSeries> series;
  for (size_t r = 0; r < cases.rows; ++r) {
    const std::string& id = cases.columns[id_col].s[r];
    if (!FileExists(CaseRunPath(dir, layout, id))) continue;  // failed cases have no histories
    h5::File f;
    try {
      f = OpenCaseFile(dir, layout, id);
      series.push_back(ReadChannelSeries(f, channel));
    } catch (const ChannelError& e) {
      throw QueryError("--channel: case " + id + ": " + e.what());
    } catch (const DamagedCaseFile& e) {
      // A damaged case: left out, said, and the others go on.
      if (warnings) *warnings << "warning: " << e.what() << ": left out of the stack\n";
      continue;
    }
    st.cases.push_back(id);
    std::vector<double> p;
    for (const std::string& name : st.parameter_names) {
      const int c = cases.Find(name);
      p.push_back(c >= 0 && cases.columns[c].type == h5::Column::kFloat64 ? cases.columns[c].f[r] : kNaN);
    }
    st.parameters.push_back(std::move(p));
  }
  if (series.empty()) throw QueryError("stack: no case with a run file matches" + (where.empty() ? "" : " --where " + where));
  // One time axis: the longest; shorter records (diverged cases) are the
  // same samples cut short and are padded with NaN.
  size_t longest = 0;
  for (size_t k = 0; k < series.size(); ++k)
    if (series[k].time.size() > series[longest].time.size()) longest = k;
  st.time = series[longest].time;
  st.width = series[longest].width;
  st.components = series[longest].components;
  st.units = series[longest].units;
  st.description = series[longest].description;
  const size_t nt = st.time.size(), w = st.width;
  st.values.assign(series.size() * nt * w, kNaN);
  for (size_t k = 0; k < series.size(); ++k) {
    const ChannelSeries& cs = series[k];
    if (cs.width != w || !std::equal(cs.time.begin(), cs.time.end(), st.time.begin()))
      throw QueryError("stack: case " + st.cases[k] + " has other output times than case " + st.cases[longest] +
                       " (a swept output step or t_end?): select cases with the same times (--where)");
    std::copy(cs.values.begin(), cs.values.end(), st.values.begin() + k * nt * w);
  }
  return st;
}

h5::Table StackTable(const StackedChannel& st) {
  h5::Table t;
  const size_t nt = st.time.size(), w = st.width, n = st.cases.size();
  t.rows = n * nt;
  h5::Column id = TextColumn("case", {});
  std::vector<h5::Column> params;
  for (const std::string& name : st.parameter_names) {
    h5::Column c;
    c.name = name;
    params.push_back(std::move(c));
  }
  h5::Column time;
  time.name = "time";
  time.units = "s";
  const std::string leaf = st.path.substr(st.path.rfind('/') + 1);
  std::vector<h5::Column> comps(w);
  for (size_t k = 0; k < w; ++k) {
    comps[k].name = w == 1 ? leaf : leaf + "." + st.components[k];
    comps[k].units = st.units;
  }
  for (size_t c = 0; c < n; ++c)
    for (size_t r = 0; r < nt; ++r) {
      id.s.push_back(st.cases[c]);
      for (size_t p = 0; p < params.size(); ++p) params[p].f.push_back(st.parameters[c][p]);
      time.f.push_back(st.time[r]);
      for (size_t k = 0; k < w; ++k) comps[k].f.push_back(st.values[(c * nt + r) * w + k]);
    }
  t.columns.push_back(std::move(id));
  for (h5::Column& c : params) t.columns.push_back(std::move(c));
  t.columns.push_back(std::move(time));
  for (h5::Column& c : comps) t.columns.push_back(std::move(c));
  return t;
}

void WriteStackFile(const StackedChannel& st, const std::string& path) {
  AtomicOutput out(path);
  {
    h5::File f = h5::File::Create(out.temp_path());
    const size_t n = st.cases.size(), nt = st.time.size(), w = st.width;
    f.SetAttr("/", "schema", "openkrash.stack/1");
    f.SetAttr("/", "channel", st.path);
    f.WriteArray("/case", st.cases, "case ids");
    f.MakeScale("/case");
    f.WriteArray("/time", st.time.data(), {nt}, "s", "output times");
    f.MakeScale("/time");
    std::vector<std::string> scales = {"/case", "/time"};
    h5::Dims dims = {n, nt};
    if (w > 1) {
      const std::string comp = w == 3 ? "/xyz" : "/dof6";
      f.WriteArray(comp, st.components, "components");
      f.MakeScale(comp);
      scales.push_back(comp);
      dims.push_back(w);
    }
    if (!st.parameter_names.empty()) {
      f.WriteArray("/parameter", st.parameter_names, "sweep parameters");
      f.MakeScale("/parameter");
      std::vector<double> p;
      for (const auto& row : st.parameters) p.insert(p.end(), row.begin(), row.end());
      f.WriteArray("/parameters", p.data(), {n, st.parameter_names.size()}, "", "parameter values of each case");
      f.AttachScales("/parameters", {"/case", "/parameter"});
    }
    const std::string leaf = "/" + st.path.substr(st.path.rfind('/') + 1);
    f.WriteArray(leaf, st.values.data(), dims, st.units, st.description);
    f.AttachScales(leaf, scales);
    f.SetAttr(leaf, "channel", st.path);
    f.Close();
  }
  out.Commit();
}

namespace {

int QuerySummary(const QueryArgs& a, Format fmt, std::ostream& out, std::ostream* warnings) {
  const ResultsData d = CollectResults(a.dir);
  if (warnings)
    for (const std::string& w : d.DamagedWarnings()) *warnings << "warning: " << w << "\n";
  // Finished cases with a criterion that cannot be judged (the others have
  // no result: counted by their status).
  const size_t unknown = std::count_if(d.rows.begin(), d.rows.end(), [](const CaseRow& r) {
    return r.status == kCaseFinished && r.verdict.overall == Verdict::kUnknown;
  });
  const std::vector<std::pair<std::string, int64_t>> counts = {
      {"total", static_cast<int64_t>(d.planned)},
      {"recorded", static_cast<int64_t>(d.rows.size())},
      {"finished", static_cast<int64_t>(d.Count(kCaseFinished))},
      {"failed", static_cast<int64_t>(d.Failed())},
      {"diverged", static_cast<int64_t>(d.Count(kCaseDiverged))},
      {"invalid", static_cast<int64_t>(d.Count(kCaseInvalid))},
      {"error", static_cast<int64_t>(d.Count(kCaseError))},
      {"damaged", static_cast<int64_t>(d.Count(kCaseDamaged))},
      {"pass", static_cast<int64_t>(d.Passed())},
      {"unknown", static_cast<int64_t>(unknown)},
      {"pending", static_cast<int64_t>(d.planned - std::min(d.planned, d.rows.size()))}};
  const h5::Table env = EnvelopeTable(d);
  if (fmt == Format::kJson) {
    json c = json::object();
    for (const auto& [k, v] : counts) c[k] = v;
    json o = {{"dir", a.dir}, {"counts", c}};
    if (d.envelope) o["envelope"] = {{"name", EnvelopeName(*d.envelope)}, {"rows", TableJson(env)}};
    out << o.dump(2) << "\n";
    return 0;
  }
  h5::Table t;
  t.rows = counts.size();
  h5::Column k, v;
  k.name = "count";
  k.type = h5::Column::kString;
  v.name = "value";
  v.type = h5::Column::kInt64;
  for (const auto& [name, n] : counts) k.s.push_back(name), v.i.push_back(n);
  t.columns = {std::move(k), std::move(v)};
  PrintTable(t, fmt, out, a.units_row);
  if (d.envelope) {
    out << "\n";
    if (fmt == Format::kTable) out << "envelope " << EnvelopeName(*d.envelope) << ":\n";
    PrintTable(env, fmt, out, a.units_row);
  }
  return 0;
}

}  // namespace

// --- RowFilter -----------------------------------------------------------------

RowFilter RowFilter::Parse(const std::string& expr, const h5::Table& table) {
  RowFilter f;
  f.table_ = &table;
  Parser p(expr, table, &f.nodes_);
  f.root_ = p.ParseAll();
  return f;
}

double RowFilter::Number(const Operand& o, size_t row) const {
  if (o.column < 0) return o.number;
  const h5::Column& c = table_->columns[o.column];
  return c.type == h5::Column::kInt64 ? static_cast<double>(c.i[row]) : c.f[row];
}

const std::string& RowFilter::Text(const Operand& o, size_t row) const {
  return o.column < 0 ? o.text : table_->columns[o.column].s[row];
}

bool RowFilter::Eval(int i, size_t row) const {
  const Node& n = nodes_[i];
  switch (n.kind) {
    case Node::kAnd:
      return Eval(n.a, row) && Eval(n.b, row);
    case Node::kOr:
      return Eval(n.a, row) || Eval(n.b, row);
    case Node::kNot:
      return !Eval(n.a, row);
    case Node::kCmp:
      if (n.lhs.is_text) return Compare(n.op, Text(n.lhs, row), Text(n.rhs, row));
      return Compare(n.op, Number(n.lhs, row), Number(n.rhs, row));
  }
  return false;
}

bool RowFilter::Matches(size_t row) const { return root_ < 0 || Eval(root_, row); }

// --- tables --------------------------------------------------------------------

Format ParseFormat(const std::string& name) {
  if (name == "table" || name.empty()) return Format::kTable;
  if (name == "csv") return Format::kCsv;
  if (name == "json") return Format::kJson;
  throw QueryError("--format: must be table, csv or json, got '" + name + "'");
}

h5::Table FilterTable(const h5::Table& t, const std::string& where, const std::vector<std::string>& columns) {
  std::vector<int> cols;
  if (columns.empty() || (columns.size() == 1 && columns[0] == "all")) {
    for (size_t c = 0; c < t.columns.size(); ++c) cols.push_back(static_cast<int>(c));
  } else {
    for (const std::string& name : columns) {
      const int c = t.Find(name);
      if (c < 0) throw QueryError("--columns: unknown column '" + name + "' (columns: " + ColumnList(t) + ")");
      cols.push_back(c);
    }
  }
  std::vector<size_t> rows;
  if (where.find_first_not_of(" \t") == std::string::npos) {
    for (size_t r = 0; r < t.rows; ++r) rows.push_back(r);
  } else {
    const RowFilter f = RowFilter::Parse(where, t);
    for (size_t r = 0; r < t.rows; ++r)
      if (f.Matches(r)) rows.push_back(r);
  }
  h5::Table out;
  out.rows = rows.size();
  for (int c : cols) {
    const h5::Column& src = t.columns[c];
    h5::Column dst;
    dst.name = src.name;
    dst.type = src.type;
    dst.units = src.units;
    for (size_t r : rows) {
      if (src.type == h5::Column::kFloat64) dst.f.push_back(src.f[r]);
      else if (src.type == h5::Column::kInt64) dst.i.push_back(src.i[r]);
      else dst.s.push_back(src.s[r]);
    }
    out.columns.push_back(std::move(dst));
  }
  return out;
}

void PrintTable(const h5::Table& t, Format format, std::ostream& out, bool units_row) {
  if (format == Format::kJson) {
    if (units_row) throw QueryError("--units-row: for --format csv or table (JSON has no header row)");
    out << TableJson(t).dump(2) << "\n";
    return;
  }
  if (format == Format::kCsv) {
    for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << CsvQuote(t.columns[c].name);
    out << "\n";
    if (units_row) {
      for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << CsvQuote(t.columns[c].units);
      out << "\n";
    }
    for (size_t r = 0; r < t.rows; ++r) {
      for (size_t c = 0; c < t.columns.size(); ++c) out << (c ? "," : "") << CsvQuote(Cell(t.columns[c], r, format));
      out << "\n";
    }
    return;
  }
  // Aligned: numbers to the right, text to the left.
  std::vector<std::vector<std::string>> cells(t.columns.size());
  std::vector<size_t> width(t.columns.size());
  for (size_t c = 0; c < t.columns.size(); ++c) {
    width[c] = std::max(t.columns[c].name.size(), units_row ? t.columns[c].units.size() : 0);
    for (size_t r = 0; r < t.rows; ++r) {
      std::string s = Cell(t.columns[c], r, format);
      for (char& ch : s)
        if (ch == '\n') ch = ' ';
      width[c] = std::max(width[c], s.size());
      cells[c].push_back(std::move(s));
    }
  }
  auto pad = [&](const std::string& s, size_t c) {
    const std::string fill(width[c] - std::min(width[c], s.size()), ' ');
    return t.columns[c].type == h5::Column::kString ? s + fill : fill + s;
  };
  std::string line;
  for (size_t c = 0; c < t.columns.size(); ++c) line += (c ? "  " : "") + pad(t.columns[c].name, c);
  while (!line.empty() && line.back() == ' ') line.pop_back();
  out << line << "\n";
  if (units_row) {
    line.clear();
    for (size_t c = 0; c < t.columns.size(); ++c) line += (c ? "  " : "") + pad(t.columns[c].units, c);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
  for (size_t r = 0; r < t.rows; ++r) {
    line.clear();
    for (size_t c = 0; c < t.columns.size(); ++c) line += (c ? "  " : "") + pad(cells[c][r], c);
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
}

namespace {

// The directory's results built in memory (no results.h5 yet), each damaged
// case said on `warnings`.
ResultsData CollectWarning(const std::string& dir, std::ostream* warnings) {
  ResultsData d = CollectResults(dir);
  if (warnings)
    for (const std::string& w : d.DamagedWarnings()) *warnings << "warning: " << w << "\n";
  return d;
}

}  // namespace

h5::Table LoadCasesTable(const std::string& dir, std::ostream* warnings) {
  const std::string path = ResultsPath(dir);
  if (FileExists(path)) return h5::File::OpenReadOnly(path).ReadTable("/cases");
  return CasesTable(CollectWarning(dir, warnings));
}

h5::Table LoadEnvelopeTable(const std::string& dir, std::ostream* warnings) {
  const std::string path = ResultsPath(dir);
  if (FileExists(path)) {
    const h5::File f = h5::File::OpenReadOnly(path);
    if (f.Exists("/envelopes")) {
      const std::vector<h5::Entry> list = f.List("/envelopes");
      if (!list.empty()) return f.ReadTable("/envelopes/" + list.front().name);
    }
    return h5::Table{};
  }
  return EnvelopeTable(CollectWarning(dir, warnings));
}

std::vector<std::string> DefaultCaseColumns(const h5::Table& t, const std::vector<std::string>& parameters) {
  std::vector<std::string> out;
  auto add = [&](const std::string& name) {
    if (t.Find(name) >= 0 && std::find(out.begin(), out.end(), name) == out.end()) out.push_back(name);
  };
  for (const char* c : {"id", "label", "status"}) add(c);
  for (const std::string& p : parameters) add(p);
  for (const char* c : {"pass", "margin", "governing"}) add(c);
  for (const h5::Column& c : t.columns)
    if (c.name.rfind("pass:", 0) == 0 || c.name.rfind("margin:", 0) == 0) add(c.name);
  return out;
}

int RunQuery(const QueryArgs& a, std::ostream& out, std::ostream* warnings) {
  const Format fmt = ParseFormat(a.format);
  if (!FileExists(ManifestPath(a.dir)))
    throw QueryError(a.dir + ": no manifest.json: not a sweep result directory");
  if (a.what == "cases") {
    const h5::Table t = LoadCasesTable(a.dir, warnings);
    // No --columns: the parameters, status and criteria; "default" in a
    // list stands for those, "all" alone for every column.
    std::vector<std::string> columns;
    const bool plain = a.columns.empty() || std::find(a.columns.begin(), a.columns.end(), "default") != a.columns.end();
    std::vector<std::string> defaults;
    if (plain) {
      const std::optional<Manifest> m = ReadManifest(a.dir, /*generate=*/false);
      defaults = DefaultCaseColumns(t, m ? m->parameter_names : std::vector<std::string>{});
    }
    if (a.columns.empty()) columns = defaults;
    for (const std::string& c : a.columns) {
      if (c == "default") columns.insert(columns.end(), defaults.begin(), defaults.end());
      else columns.push_back(c);
    }
    if (std::count(columns.begin(), columns.end(), "all") && columns.size() > 1)
      throw QueryError("--columns: 'all' stands alone (every column); got " + std::to_string(columns.size()) +
                       " names");
    PrintTable(FilterTable(t, a.where, columns), fmt, out, a.units_row);
    return 0;
  }
  if (a.what == "envelope") {
    const h5::Table t = LoadEnvelopeTable(a.dir, warnings);
    if (t.columns.empty()) throw QueryError("envelope: the sweep has no \"envelope\" block");
    PrintTable(FilterTable(t, a.where, a.columns), fmt, out, a.units_row);
    return 0;
  }
  if (a.what == "case") return QueryCase(a, fmt, out);
  if (a.what == "summary") return QuerySummary(a, fmt, out, warnings);
  if (a.what == "stack") return QueryStack(a, fmt, out, warnings);
  throw QueryError("query: unknown request '" + a.what + "' (cases, envelope, case ID, summary, stack)");
}

}  // namespace openkrash
