// Reading VAL II back (val2_parse.h): the text layer, then the replay of the plan program.
#include "somaplan/val2/val2_parse.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <optional>

#include "somaplan/core/errors.h"
#include "somaplan/val2/val2.h"

namespace somaplan {

namespace {

[[noreturn]] void syntax(int line, const std::string& message) {
  throw InputError("val2_syntax", "line " + std::to_string(line), message);
}

[[noreturn]] void bad_plan(int line, const std::string& message) {
  throw InputError("val2_plan", line > 0 ? "line " + std::to_string(line) : "", message);
}

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
  return std::string(s.substr(a, b - a));
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

bool ident_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}
bool ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_';
}

// --- Tokens ---

struct Token {
  enum Kind { ident, number, symbol, end } kind = end;
  std::string text;
  double value = 0;
};

std::vector<Token> tokenize(std::string_view s, int line) {
  std::vector<Token> out;
  size_t i = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t') {
      ++i;
    } else if (ident_start(c)) {
      size_t j = i;
      while (j < s.size() && ident_char(s[j])) ++j;
      out.push_back({Token::ident, std::string(s.substr(i, j - i)), 0});
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) ||
               ((c == '-' || c == '+' || c == '.') && i + 1 < s.size() &&
                (std::isdigit(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '.'))) {
      size_t j = i + 1;
      while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '.')) ++j;
      const std::string text(s.substr(i, j - i));
      char* endp = nullptr;
      const double v = std::strtod(text.c_str(), &endp);
      if (endp == nullptr || *endp != '\0') syntax(line, "malformed number '" + text + "'");
      out.push_back({Token::number, text, v});
      i = j;
    } else if (std::string_view("(),:*=").find(c) != std::string_view::npos) {
      out.push_back({Token::symbol, std::string(1, c), 0});
      ++i;
    } else {
      syntax(line, std::string("unexpected character '") + c + "'");
    }
  }
  out.push_back({Token::end, "", 0});
  return out;
}

struct Cursor {
  const std::vector<Token>& t;
  size_t at = 0;
  int line;
  const Token& peek() const { return t[at]; }
  bool is(const char* sym) const { return t[at].kind == Token::symbol && t[at].text == sym; }
  void expect(const char* sym, const char* what) {
    if (!is(sym)) {
      syntax(line, std::string("expected '") + sym + "' " + what + ", found " +
                       (t[at].kind == Token::end ? std::string("the end of the line")
                                                 : "'" + t[at].text + "'"));
    }
    ++at;
  }
};

std::pair<char, double> rotation(Cursor& c) {
  const Token& t = c.peek();
  const std::string u = upper(t.text);
  if (t.kind != Token::ident || (u != "RZ" && u != "RY"))
    syntax(c.line, "expected RZ(angle) or RY(angle), found '" + t.text + "'");
  ++c.at;
  c.expect("(", "after the rotation's name");
  if (c.peek().kind != Token::number) syntax(c.line, u + " takes a number of degrees");
  const double deg = c.peek().value;
  ++c.at;
  c.expect(")", "closing the rotation");
  return {u[1], deg};
}

bool is_rotation_start(const Cursor& c) {
  if (c.peek().kind != Token::ident) return false;
  const std::string u = upper(c.peek().text);
  return (u == "RZ" || u == "RY" || u == "RX") && c.t[c.at + 1].kind == Token::symbol &&
         c.t[c.at + 1].text == "(";
}

Val2Value value(Cursor& c) {
  Val2Value v;
  const Token& t = c.peek();
  if (t.kind == Token::number) {
    v.kind = Val2Value::Kind::number;
    v.number = t.value;
    ++c.at;
    if (c.is("*")) {
      ++c.at;
      if (c.peek().kind != Token::ident) syntax(c.line, "expected a variable after '*'");
      v.kind = Val2Value::Kind::scaled;
      v.name = c.peek().text;
      ++c.at;
    }
    return v;
  }
  if (t.kind != Token::ident) syntax(c.line, "expected a value, found '" + t.text + "'");
  if (is_rotation_start(c)) {
    v.kind = Val2Value::Kind::transform;
    v.turns.push_back(rotation(c));
  } else {
    v.kind = Val2Value::Kind::name;
    v.name = t.text;
    ++c.at;
  }
  while (c.is(":")) {
    ++c.at;
    v.kind = Val2Value::Kind::transform;
    v.turns.push_back(rotation(c));
  }
  return v;
}

// --- Replay helpers ---

int dot(Cell a, Cell b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

Cells relative(const Cells& cells, Cell origin) {
  Cells out;
  for (Cell c : cells) out.push_back(c - origin);
  return sorted(std::move(out));
}

int whole(double v, int line, const std::string& what) {
  if (std::floor(v) != v || std::abs(v) > (1 << 20))
    bad_plan(line, what + " must be a whole number, got " + std::to_string(v));
  return static_cast<int>(v);
}

int angle(double v, int line, const std::string& what) {
  const int a = whole(v, line, what);
  if (a % 90 != 0)
    bad_plan(line, what + " must be a multiple of 90 degrees, got " + std::to_string(a));
  return a;
}

std::string kind_name(Val2Value::Kind k) {
  switch (k) {
    case Val2Value::Kind::number:
      return "a number";
    case Val2Value::Kind::scaled:
      return "a multiple of a variable";
    case Val2Value::Kind::name:
      return "a name";
    case Val2Value::Kind::transform:
      return "a transformation";
  }
  return "?";
}

// The call's argument list checked against a signature: n numbers, names, transforms...
void expect_args(const Val2Call& call, const std::vector<Val2Value::Kind>& kinds) {
  if (call.args.size() != kinds.size())
    bad_plan(call.line, call.program + " takes " + std::to_string(kinds.size()) +
                            " arguments, got " + std::to_string(call.args.size()));
  for (size_t i = 0; i < kinds.size(); ++i) {
    if (call.args[i].kind != kinds[i])
      bad_plan(call.line, call.program + " argument " + std::to_string(i + 1) + " must be " +
                              kind_name(kinds[i]) + ", got " + kind_name(call.args[i].kind));
  }
}

// A transformation "base:RZ(a)" or "RZ(a)": the roll it commands (a roll r is written RZ(-r)).
int roll_of(const Val2Value& v, const Val2Call& call, int arg, const std::string& base_required) {
  const std::string what = call.program + " argument " + std::to_string(arg);
  if (v.name != base_required)
    bad_plan(call.line, what + " must be relative to " +
                            (base_required.empty() ? "nothing" : base_required) + ", got " +
                            (v.name.empty() ? "no base" : v.name));
  if (v.turns.size() != 1 || v.turns[0].first != 'Z')
    bad_plan(call.line, what + " must be one RZ(angle)");
  return -angle(v.turns[0].second, call.line, what + "'s roll");
}

int tilt_of(const Val2Value& v, const Val2Call& call, int arg) {
  const std::string what = call.program + " argument " + std::to_string(arg);
  if (!v.name.empty() || v.turns.size() != 1 || v.turns[0].first != 'Y')
    bad_plan(call.line, what + " must be one RY(angle)");
  const int t = angle(v.turns[0].second, call.line, what + "'s tilt");
  if (t < -90 || t > 90)
    bad_plan(call.line, what + ": a tilt is -90, 0 or 90, got " + std::to_string(t));
  return t;
}

Cell cell_args(const Val2Call& call, size_t first) {
  return {whole(call.args[first].number, call.line, call.program + " cell"),
          whole(call.args[first + 1].number, call.line, call.program + " cell"),
          whole(call.args[first + 2].number, call.line, call.program + " cell")};
}

FingerAxis axis_of_vector(Cell v) {
  return v.x != 0 ? FingerAxis::x : FingerAxis::y;
}

}  // namespace

const Val2Program* Val2Module::find(std::string_view name) const {
  for (const Val2Program& p : programs)
    if (p.name == name) return &p;
  return nullptr;
}

Val2Module parse_val2(std::string_view text) {
  Val2Module module;
  std::optional<Val2Program> open;
  bool seen_end = false;    // the last program ended (a form feed may follow)
  bool form_known = false;  // module_form decided by the first .END's successor
  bool finished = false;    // SUB seen
  int line = 0;
  size_t at = 0;
  while (at < text.size()) {
    ++line;
    size_t nl = text.find('\n', at);
    std::string_view raw =
        text.substr(at, nl == std::string_view::npos ? text.size() - at : nl - at);
    at = nl == std::string_view::npos ? text.size() : nl + 1;
    if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
    if (finished) {
      if (!trim(raw).empty()) syntax(line, "text after the module's closing SUB (0x1a)");
      continue;
    }
    if (!raw.empty() && raw.front() == '\f') {
      if (!seen_end || open) syntax(line, "a form feed may only follow a program's .END");
      if (form_known && !module.module_form)
        syntax(line, "a form feed in a text-form file (the first program ended without one)");
      module.module_form = true;
      form_known = true;
      raw.remove_prefix(1);
      seen_end = false;
    } else if (seen_end && !form_known) {
      form_known = true;  // text form: the first program ended without a form feed
    } else if (seen_end && module.module_form) {
      syntax(line, "in module form every program ends with a form feed after .END");
    }
    if (!raw.empty() && raw.front() == '\x1a') {
      if (!module.module_form) syntax(line, "SUB (0x1a) ends only a module-form file");
      if (open) syntax(line, "SUB (0x1a) inside program " + open->name);
      if (!trim(raw.substr(1)).empty()) syntax(line, "text after the module's closing SUB");
      finished = true;
      continue;
    }
    for (char c : raw) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
        char hex[8];
        std::snprintf(hex, sizeof hex, "0x%02x", static_cast<unsigned char>(c));
        syntax(line, std::string("unexpected control character ") + hex);
      }
    }
    std::string_view code = raw.substr(0, raw.find(';'));
    const std::string stmt = trim(code);
    if (stmt.empty()) continue;
    if (seen_end && !module.module_form) seen_end = false;
    const std::string head = upper(stmt.substr(0, stmt.find_first_of(" \t(")));
    if (head == ".PROGRAM") {
      if (open) syntax(line, ".PROGRAM inside program " + open->name + " (no .END)");
      seen_end = false;
      const std::vector<Token> toks = tokenize(trim(stmt.substr(8)), line);
      Cursor c{toks, 0, line};
      if (c.peek().kind != Token::ident) syntax(line, ".PROGRAM needs a program name");
      Val2Program p;
      p.line = line;
      p.name = c.peek().text;
      ++c.at;
      c.expect("(", "after the program's name");
      while (!c.is(")")) {
        if (c.peek().kind != Token::ident) syntax(line, "a parameter must be a name");
        p.params.push_back(c.peek().text);
        ++c.at;
        if (!c.is(")")) c.expect(",", "between parameters");
      }
      ++c.at;
      if (c.peek().kind != Token::end) syntax(line, "text after the parameter list");
      if (module.find(p.name)) syntax(line, "program " + p.name + " is defined twice");
      open = std::move(p);
      continue;
    }
    if (head == ".END") {
      if (!open) syntax(line, ".END outside a program");
      if (stmt.size() != 4) syntax(line, "text after .END");
      module.programs.push_back(std::move(*open));
      open.reset();
      seen_end = true;
      continue;
    }
    if (!open) syntax(line, "statement outside a program: '" + stmt + "'");
    Val2Statement s;
    s.line = line;
    s.text = stmt;
    const size_t eq = stmt.find('=');
    const std::string first = stmt.substr(0, stmt.find_first_of(" \t=("));
    if (eq != std::string::npos && trim(stmt.substr(0, eq)) == first && !first.empty() &&
        ident_start(first[0]) && upper(first) != "IF" && upper(first) != "FOR" &&
        upper(first) != "SET") {
      s.keyword = "=";
    } else {
      s.keyword = head;
    }
    open->body.push_back(std::move(s));
  }
  if (open)
    syntax(line,
           "program " + open->name + " (line " + std::to_string(open->line) + ") has no .END");
  if (module.module_form && !finished) syntax(line, "the module does not end with SUB (0x1a)");
  if (module.programs.empty()) syntax(line, "no program in the text");
  return module;
}

Val2Value parse_value(std::string_view text, int line) {
  const std::vector<Token> toks = tokenize(text, line);
  Cursor c{toks, 0, line};
  Val2Value v = value(c);
  if (c.peek().kind != Token::end) syntax(line, "unexpected '" + c.peek().text + "' after a value");
  return v;
}

Val2Call parse_call(const Val2Statement& statement) {
  const std::vector<Token> toks = tokenize(statement.text, statement.line);
  Cursor c{toks, 0, statement.line};
  if (c.peek().kind != Token::ident || upper(c.peek().text) != "CALL")
    syntax(statement.line, "expected CALL, found '" + c.peek().text + "'");
  ++c.at;
  if (c.peek().kind != Token::ident) syntax(statement.line, "CALL needs a program name");
  Val2Call call;
  call.line = statement.line;
  call.program = c.peek().text;
  ++c.at;
  c.expect("(", "after the called program's name");
  while (!c.is(")")) {
    call.args.push_back(value(c));
    if (!c.is(")")) c.expect(",", "between arguments");
  }
  ++c.at;
  if (c.peek().kind != Token::end) syntax(statement.line, "text after the argument list");
  return call;
}

Val2Header val2_header(const Plan& plan) {
  Val2Header h{plan.target, plan.parts, plan.robot, {}};
  for (const Step& s : plan.steps) h.layout.push_back({s.part, s.location, s.presented});
  return h;
}

Val2Reading plan_from_val2(std::string_view text, const Val2Header& header,
                           const std::string& program) {
  const Val2Module module = parse_val2(text);
  const Val2Program* main = module.find(program);
  if (!main) bad_plan(0, "the text has no program named " + program);

  Val2Reading out;
  Plan& plan = out.plan;
  plan.target = header.target;
  plan.parts = header.parts;
  plan.robot = header.robot;
  if (plan.target.cells.empty()) bad_plan(0, "the header's target has no cells");

  // sinit: the settings, each set once.
  const Val2Program* sinit = module.find("sinit");
  if (!sinit) bad_plan(0, "the text has no program sinit (the settings)");
  std::map<std::string, std::pair<double, int>> settings;  // name -> (value in cubits, line)
  double cubit = 0;
  for (const Val2Statement& s : sinit->body) {
    if (s.keyword != "=") bad_plan(s.line, "sinit may only set variables, found " + s.keyword);
    const size_t eq = s.text.find('=');
    const std::string name = trim(s.text.substr(0, eq));
    const Val2Value v = parse_value(trim(s.text.substr(eq + 1)), s.line);
    if (settings.count(name)) bad_plan(s.line, name + " is set twice in sinit");
    if (name == "cubit") {
      if (v.kind != Val2Value::Kind::number || v.number <= 0)
        bad_plan(s.line, "cubit must be set to a positive number of mm");
      cubit = v.number;
      settings[name] = {1, s.line};
    } else {
      if (v.kind != Val2Value::Kind::scaled || v.name != "cubit")
        bad_plan(s.line, name + " must be set as a multiple of cubit");
      settings[name] = {v.number, s.line};
    }
  }
  for (const char* need : {"cubit", "gap", "depth", "spring", "drop", "clear"})
    if (!settings.count(need)) bad_plan(sinit->line, std::string("sinit does not set ") + need);
  plan.robot.cubit_mm = cubit;
  plan.robot.pad_cubits = settings["gap"].first;
  plan.robot.grip_depth_cubits = settings["depth"].first;
  plan.robot.finger_spring_cubits = settings["spring"].first;
  plan.robot.drop_cubits = settings["drop"].first;

  // The centre cell of the target (RULES.md 2): the frame of zpcalc and zvpaticube.
  const Box box = bounding_box(plan.target.cells);
  auto floor_half = [](int a, int b) {
    const int s = a + b;
    return s >= 0 ? s / 2 : -((-s + 1) / 2);
  };
  plan.centre = {floor_half(box.min.x, box.max.x), floor_half(box.min.y, box.max.y), 0};

  struct GetLocation {
    std::string base;
    int height = 0;
  };
  struct PutLocation {
    std::string base;
    Cell offset;
    int pad_x = 0, pad_y = 0;
  };
  std::map<std::string, GetLocation> gets;
  std::map<std::string, PutLocation> puts;

  enum class Phase { start, setup, pat, acquired, done, relaxed, parked };
  Phase phase = Phase::start;
  Step step;
  StepRolls rolls;
  HeldPose held;  // relative to the gripped cubie, in the gripper's frame (roll 0)
  std::vector<int> pat_rolls;

  auto split_location = [&](const std::string& name, const char* suffix, int line) {
    const std::string sfx = suffix;
    if (name.size() <= sfx.size() || name.compare(name.size() - sfx.size(), sfx.size(), sfx))
      bad_plan(line, "expected a location named <taught>" + sfx + ", got " + name);
    return name.substr(0, name.size() - sfx.size());
  };

  for (const Val2Statement& st : main->body) {
    if (phase == Phase::parked) bad_plan(st.line, "statement after MOVES park");
    if (st.keyword == "RELAX") {
      if (phase != Phase::done || st.text.size() != 5)
        bad_plan(st.line, "RELAX belongs after zvpaticube");
      phase = Phase::relaxed;
      continue;
    }
    if (st.keyword == "MOVES") {
      if (phase != Phase::relaxed || upper(trim(st.text.substr(5))) != "PARK")
        bad_plan(st.line, "the plan program ends with RELAX, MOVES park");
      phase = Phase::parked;
      continue;
    }
    if (st.keyword != "CALL")
      bad_plan(st.line,
               "the plan program holds only CALLs, RELAX and MOVES park, found " + st.keyword);
    const Val2Call call = parse_call(st);
    if (!module.find(call.program))
      bad_plan(call.line, "CALL of " + call.program + ", which the text does not define");
    using K = Val2Value::Kind;
    const std::string& p = call.program;
    if (phase == Phase::start) {
      if (p != "sinit" || !call.args.empty())
        bad_plan(call.line, "the plan starts with CALL sinit()");
      phase = Phase::setup;
      continue;
    }
    if (p == "zjustz") {
      if (phase != Phase::setup) bad_plan(call.line, "zjustz belongs before the first placing");
      expect_args(call, {K::name, K::name, K::number});
      const std::string base = split_location(call.args[0].name, ".get", call.line);
      if (base != call.args[1].name)
        bad_plan(call.line, call.args[0].name + " must be set from " + base);
      if (gets.count(call.args[0].name)) bad_plan(call.line, call.args[0].name + " set twice");
      gets[call.args[0].name] = {base, whole(call.args[2].number, call.line, "zjustz height")};
      continue;
    }
    if (p == "zpcalc") {
      if (phase != Phase::setup) bad_plan(call.line, "zpcalc belongs before the first placing");
      expect_args(
          call, {K::name, K::name, K::number, K::number, K::number, K::scaled, K::scaled, K::name});
      if (call.args[0].name != "centre") bad_plan(call.line, "zpcalc is relative to centre");
      const std::string base = split_location(call.args[1].name, ".put", call.line);
      if (call.args[5].name != "gap" || call.args[6].name != "gap")
        bad_plan(call.line, "zpcalc's pad offsets are multiples of gap");
      if (call.args[7].name != "drop") bad_plan(call.line, "zpcalc's allowance is drop");
      if (puts.count(call.args[1].name)) bad_plan(call.line, call.args[1].name + " set twice");
      const int px = whole(call.args[5].number, call.line, "pad offset");
      const int py = whole(call.args[6].number, call.line, "pad offset");
      if (px < 0 || py < 0) bad_plan(call.line, "pad offsets are not negative");
      puts[call.args[1].name] = {base, cell_args(call, 2), px, py};
      continue;
    }
    if (p == "zpatget") {
      if (phase != Phase::setup && phase != Phase::pat && phase != Phase::acquired &&
          phase != Phase::start)
        bad_plan(call.line, "zpatget after zvpaticube");
      if (phase == Phase::pat || phase == Phase::acquired)
        bad_plan(call.line, "the previous placing (" + step.part + ") has no zput");
      expect_args(call, {K::name, K::transform, K::number, K::number, K::number, K::number,
                         K::transform, K::number, K::number, K::number, K::number});
      step = Step{};
      rolls = StepRolls{};
      step.location = call.args[0].name;
      const Presentation* pres = nullptr;
      for (const Presentation& pr : header.layout)
        if (pr.location == step.location) pres = &pr;
      if (!pres) bad_plan(call.line, "no part is presented at " + step.location);
      if (pres->cells.empty())
        bad_plan(call.line, "the header presents no cells at " + step.location);
      for (const Step& done : plan.steps)
        if (done.location == step.location)
          bad_plan(call.line, "the part at " + step.location + " is placed twice");
      step.part = pres->part;
      step.presented = pres->cells;
      rolls.pat_y_roll = roll_of(call.args[1], call, 2, "");
      rolls.pat_x_roll = roll_of(call.args[6], call, 7, "");
      // The pats give the part's faces from the gripped cubie's column: that cubie's x and y.
      std::optional<int> gx, gy;
      for (int k = 0; k < 2; ++k) {
        const int roll = k == 0 ? rolls.pat_y_roll : rolls.pat_x_roll;
        const double lo = call.args[2 + 5 * k].number, hi = call.args[3 + 5 * k].number;
        const Cell d = roll_finger_vector(roll);
        int mn = dot(step.presented.front(), d), mx = mn;
        for (Cell c : step.presented) mn = std::min(mn, dot(c, d)), mx = std::max(mx, dot(c, d));
        // lo = mn - dot(g, d) - 0.5, hi = mx - dot(g, d) + 0.5
        const double gd = mn - lo - 0.5;
        if (std::floor(gd) != gd || std::abs((mx - gd + 0.5) - hi) > 1e-9)
          bad_plan(call.line, "zpatget's faces " + std::to_string(lo) + ".." + std::to_string(hi) +
                                  " do not fit the part presented at " + step.location);
        const int g = static_cast<int>(gd) * (d.x + d.y);  // d is +-x or +-y
        (d.x != 0 ? gx : gy) = g;
      }
      if (!gx || !gy) bad_plan(call.line, "zpatget must pat once along x and once along y");
      step.acquire_grasp.cubie = {*gx, *gy, 0};
      // Each face's push line (across the fingers) is a column with a cubie at that face.
      for (int k = 0; k < 4; ++k) {
        const int roll = k < 2 ? rolls.pat_y_roll : rolls.pat_x_roll;
        const Cell d = roll_finger_vector(roll), across{-d.y, d.x, 0};
        const double face = call.args[2 + (k / 2) * 5 + k % 2].number;
        const double line = call.args[4 + (k / 2) * 5 + k % 2].number;
        bool found = false;
        for (Cell c : step.presented)
          found = found || (dot(c - step.acquire_grasp.cubie, d) == face + (k % 2 ? -0.5 : 0.5) &&
                            dot(c - step.acquire_grasp.cubie, across) == line);
        if (!found)
          bad_plan(call.line, "zpatget's push line " + std::to_string(line) +
                                  " meets no cubie at face " + std::to_string(face) +
                                  " of the part presented at " + step.location);
      }
      phase = Phase::pat;
      continue;
    }
    if (p == "zget" || p == "zpick") {
      if (phase != Phase::pat) bad_plan(call.line, p + " belongs right after zpatget");
      if (p == "zget") {
        expect_args(call, {K::transform, K::transform});
      } else {
        expect_args(call, {K::transform});
      }
      const std::string loc = call.args[0].name;
      if (!gets.count(loc)) bad_plan(call.line, loc + " is not set by a zjustz");
      if (gets[loc].base != step.location)
        bad_plan(call.line, loc + " is not the location of the part patted at " + step.location);
      rolls.acquire_roll = roll_of(call.args[0], call, 1, loc);
      if (p == "zget") {
        const int turn = -roll_of(call.args[1], call, 2, "");  // RZ(d): first = acquire - d
        if (turn != 90 && turn != -90) bad_plan(call.line, "zget's first grip turns RZ(+-90)");
        rolls.first_roll = rolls.acquire_roll - turn;
        step.acquisition = Acquisition::get;
      } else {
        rolls.first_roll = rolls.acquire_roll;
        step.acquisition = Acquisition::pick;
      }
      Cell& g = step.acquire_grasp.cubie;
      g.z = gets[loc].height - 1;
      if (std::find(step.presented.begin(), step.presented.end(), g) == step.presented.end())
        bad_plan(call.line, "the grip at " + loc + " (cell " + to_string(g) +
                                ") is not a cubie of the part presented at " + step.location);
      step.acquire_grasp.axis = roll_axis(rolls.acquire_roll);
      held = {rotate(relative(step.presented, g), roll_rotation(-rolls.acquire_roll)),
              step.acquire_grasp.axis};
      phase = Phase::acquired;
      continue;
    }
    if (p == "zmanip") {
      if (phase != Phase::acquired)
        bad_plan(call.line, "zmanip belongs between acquisition and zput");
      expect_args(call, {K::name, K::transform, K::transform, K::number, K::number, K::number,
                         K::transform, K::transform, K::number, K::number, K::number});
      if (call.args[0].name != "table") bad_plan(call.line, "zmanip works on the table");
      ManipulationRolls r;
      r.put_roll = roll_of(call.args[1], call, 2, "");
      const int put_ry = tilt_of(call.args[2], call, 3);
      r.get_roll = roll_of(call.args[6], call, 7, "");
      const int get_ry = tilt_of(call.args[7], call, 8);
      Manipulation m;
      m.put_grasp = {cell_args(call, 3), roll_axis(r.put_roll)};
      m.put_tilt = roll_sign(r.put_roll) * put_ry;
      // The gripper at the put-down: roll, then its tilt about its own fingers.
      const Rotation put = compose(roll_rotation(r.put_roll), axis_turn(0, put_ry / 90));
      m.table = translate(rotate(held.cells, put), m.put_grasp.cubie);
      m.get_grasp = {cell_args(call, 8), roll_axis(r.get_roll)};
      m.get_tilt = roll_sign(r.get_roll) * get_ry;
      if (std::find(m.table.begin(), m.table.end(), m.get_grasp.cubie) == m.table.end())
        bad_plan(call.line, "the get's cell " + to_string(m.get_grasp.cubie) +
                                " is not a cubie of the part on the table");
      const Rotation get = compose(roll_rotation(r.get_roll), axis_turn(0, get_ry / 90));
      held = {rotate(relative(m.table, m.get_grasp.cubie), inverse(get)), m.get_grasp.axis};
      step.manipulations.push_back(std::move(m));
      rolls.manipulations.push_back(r);
      continue;
    }
    if (p == "zput") {
      if (phase != Phase::acquired) bad_plan(call.line, "zput belongs after the acquisition");
      expect_args(call, {K::transform, K::number});
      const std::string loc = call.args[0].name;
      if (!puts.count(loc)) bad_plan(call.line, loc + " is not set by a zpcalc");
      const PutLocation& put = puts[loc];
      if (put.base != step.location)
        bad_plan(call.line, loc + " is not the put location of the part from " + step.location);
      rolls.put_roll = roll_of(call.args[0], call, 1, loc);
      const int sx = whole(call.args[1].number, call.line, "zput's push");
      if (sx < -1 || sx > 1) bad_plan(call.line, "zput's push is -1, 0 or 1 cubit");
      const Cell at = plan.centre + put.offset;  // the gripped cubie at the put-down
      const Cells cells = translate(rotate(held.cells, roll_rotation(rolls.put_roll)), at);
      const Cell f = roll_finger_vector(rolls.put_roll);
      const Cell v{f.x * sx, f.y * sx, 0};
      step.final_cells = translate(cells, v);
      step.put_grasp = {at + v, roll_axis(rolls.put_roll)};
      if (sx != 0) {
        Push push;
        push.axis = axis_of_vector(v);
        push.direction = -(v.x + v.y);
        push.displaced = cells;
        step.push = push;
      }
      step.pad_x = put.pad_x;
      step.pad_y = put.pad_y;
      plan.stats.manipulations += static_cast<int>(step.manipulations.size());
      plan.stats.pushes += step.push ? 1 : 0;
      plan.steps.push_back(std::move(step));
      out.wrist.steps.push_back(std::move(rolls));
      step = Step{};
      rolls = StepRolls{};
      phase = Phase::setup;
      continue;
    }
    if (p == "zvpaticube") {
      if (phase != Phase::setup || plan.steps.empty())
        bad_plan(call.line, "zvpaticube belongs after the last zput");
      expect_args(call, {K::name, K::number, K::number, K::number, K::number, K::number, K::number,
                         K::number});
      if (call.args[0].name != "centre") bad_plan(call.line, "zvpaticube pats at centre");
      int nx = 0, ny = 0;
      for (const Step& s : plan.steps) nx = std::max(nx, s.pad_x), ny = std::max(ny, s.pad_y);
      const double want[7] = {box.min.x - plan.centre.x - 0.5,
                              box.max.x - plan.centre.x + 0.5,
                              static_cast<double>(nx),
                              box.min.y - plan.centre.y - 0.5,
                              box.max.y - plan.centre.y + 0.5,
                              static_cast<double>(ny),
                              static_cast<double>(box.max.z - box.min.z + 1)};
      static const char* names[7] = {"xlo", "xhi", "nx", "ylo", "yhi", "ny", "nz"};
      for (int i = 0; i < 7; ++i)
        if (std::abs(call.args[i + 1].number - want[i]) > 1e-9)
          bad_plan(call.line, std::string("zvpaticube's ") + names[i] + " is " +
                                  std::to_string(call.args[i + 1].number) +
                                  "; the target and pads give " + std::to_string(want[i]));
      phase = Phase::done;
      continue;
    }
    if (p == "sinit") bad_plan(call.line, "sinit is called once, first");
    bad_plan(call.line, "the plan program does not call " + p);
  }
  if (phase != Phase::parked)
    bad_plan(main->line, "program " + program + " does not end with zvpaticube, RELAX, MOVES park");
  for (const auto& [name, g] : gets) {
    bool used = false;
    for (const Step& s : plan.steps) used = used || s.location == g.base;
    if (!used) bad_plan(main->line, name + " is set but no part is got from it");
  }
  return out;
}

}  // namespace somaplan
