#include "adept_sim/val2/program.h"

#include <cctype>
#include <cstdlib>

namespace somaplan::val2 {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

namespace {

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

struct Token {
  enum class Kind { number, name, punct, end };
  Kind kind = Kind::end;
  std::string text;  // name: as written; punct: the symbol
  double value = 0;
};

// One line's tokens. A name is a letter followed by letters, digits, '.' and '_'.
class Lexer {
 public:
  Lexer(const std::string& program, int line, const std::string& text)
      : program_(program), line_(line) {
    size_t i = 0;
    while (i < text.size()) {
      const char c = text[i];
      if (c == ' ' || c == '\t') {
        ++i;
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 (c == '.' && i + 1 < text.size() &&
                  std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str() + i, &end);
        const size_t n = static_cast<size_t>(end - (text.c_str() + i));
        tokens_.push_back({Token::Kind::number, text.substr(i, n), v});
        i += n;
      } else if (std::isalpha(static_cast<unsigned char>(c))) {
        size_t j = i;
        while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) ||
                                   text[j] == '.' || text[j] == '_'))
          ++j;
        tokens_.push_back({Token::Kind::name, text.substr(i, j - i), 0});
        i = j;
      } else {
        static const char* two[] = {"<>", "<=", ">=", "=="};
        std::string sym(1, c);
        for (const char* t : two)
          if (text.compare(i, 2, t) == 0) sym = t;
        if (sym.size() == 1 && std::string("(),:+-*/=<>").find(c) == std::string::npos)
          fail(std::string("unexpected character '") + c + "'");
        tokens_.push_back({Token::Kind::punct, sym, 0});
        i += sym.size();
      }
    }
    tokens_.push_back({Token::Kind::end, "", 0});
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw ProgramError(program_, line_, what);
  }
  const Token& peek() const { return tokens_[pos_]; }
  Token next() { return tokens_[pos_ < tokens_.size() - 1 ? pos_++ : pos_]; }
  bool at_end() const { return peek().kind == Token::Kind::end; }
  bool is_punct(const char* p) const {
    return peek().kind == Token::Kind::punct && peek().text == p;
  }
  bool is_word(const char* w) const {
    return peek().kind == Token::Kind::name && upper(peek().text) == w;
  }
  void expect(const char* p) {
    if (!is_punct(p))
      fail(std::string("expected '") + p + "'" +
           (at_end() ? " at the end of the line" : " before '" + peek().text + "'"));
    ++pos_;
  }
  void expect_word(const char* w) {
    if (!is_word(w)) fail(std::string("expected ") + w);
    ++pos_;
  }
  std::string name(const char* what) {
    if (peek().kind != Token::Kind::name) fail(std::string("expected ") + what);
    return lower(next().text);
  }
  void expect_end() {
    if (!at_end()) fail("unexpected '" + peek().text + "'");
  }

 private:
  std::string program_;
  int line_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
};

// Precedence, lowest first: ':' (compound), OR, AND, NOT, comparisons, + -, * /, unary -.
class ExprParser {
 public:
  explicit ExprParser(Lexer& lex) : lex_(lex) {}

  Expr parse() { return compound(); }

 private:
  static Expr binary(char op, Expr a, Expr b) {
    Expr e;
    e.kind = Expr::Kind::binary;
    e.op = op;
    e.args.push_back(std::move(a));
    e.args.push_back(std::move(b));
    return e;
  }

  Expr compound() {
    Expr e = logical_or();
    while (lex_.is_punct(":")) {
      lex_.next();
      e = binary(':', std::move(e), logical_or());
    }
    return e;
  }
  Expr logical_or() {
    Expr e = logical_and();
    while (lex_.is_word("OR")) {
      lex_.next();
      e = binary('|', std::move(e), logical_and());
    }
    return e;
  }
  Expr logical_and() {
    Expr e = logical_not();
    while (lex_.is_word("AND")) {
      lex_.next();
      e = binary('&', std::move(e), logical_not());
    }
    return e;
  }
  Expr logical_not() {
    if (lex_.is_word("NOT")) {
      lex_.next();
      Expr e;
      e.kind = Expr::Kind::unary;
      e.op = 'N';
      e.args.push_back(logical_not());
      return e;
    }
    return comparison();
  }
  Expr comparison() {
    Expr e = additive();
    static const std::pair<const char*, char> ops[] = {{"<>", '#'}, {"<=", 'L'}, {">=", 'G'},
                                                       {"==", '='}, {"<", '<'},  {">", '>'}};
    for (const auto& [sym, op] : ops)
      if (lex_.is_punct(sym)) {
        lex_.next();
        return binary(op, std::move(e), additive());
      }
    return e;
  }
  Expr additive() {
    Expr e = multiplicative();
    while (lex_.is_punct("+") || lex_.is_punct("-")) {
      const char op = lex_.next().text[0];
      e = binary(op, std::move(e), multiplicative());
    }
    return e;
  }
  Expr multiplicative() {
    Expr e = unary();
    while (lex_.is_punct("*") || lex_.is_punct("/")) {
      const char op = lex_.next().text[0];
      e = binary(op, std::move(e), unary());
    }
    return e;
  }
  Expr unary() {
    if (lex_.is_punct("-") || lex_.is_punct("+")) {
      const bool neg = lex_.next().text == "-";
      Expr inner = unary();
      if (!neg) return inner;
      Expr e;
      e.kind = Expr::Kind::unary;
      e.op = '-';
      e.args.push_back(std::move(inner));
      return e;
    }
    return primary();
  }
  Expr primary() {
    const Token& t = lex_.peek();
    if (t.kind == Token::Kind::number) {
      Expr e;
      e.value = lex_.next().value;
      return e;
    }
    if (lex_.is_punct("(")) {
      lex_.next();
      Expr e = compound();
      lex_.expect(")");
      return e;
    }
    if (t.kind != Token::Kind::name)
      lex_.fail(t.kind == Token::Kind::end ? "an expression is missing"
                                           : "unexpected '" + t.text + "'");
    const std::string word = lex_.next().text;
    if (!lex_.is_punct("(")) {
      Expr e;
      e.kind = Expr::Kind::name;
      e.text = lower(word);
      return e;
    }
    // A function: the subset's location functions, each with its argument count.
    const std::string fn = upper(word);
    Expr e;
    e.kind = Expr::Kind::function;
    e.text = fn;
    lex_.next();  // (
    size_t want = 0;
    if (fn == "TRANS") {
      want = 3;
    } else if (fn == "RX" || fn == "RY" || fn == "RZ") {
      want = 1;
    } else if (fn == "SHIFT") {
      e.args.push_back(compound());
      lex_.expect_word("BY");
      want = 4;
    } else {
      lex_.fail("function " + word + " is not in the executed subset");
    }
    if (fn == "SHIFT") {
      for (int k = 0; k < 3; ++k) {
        if (k) lex_.expect(",");
        e.args.push_back(compound());
      }
    } else if (!lex_.is_punct(")")) {
      e.args.push_back(compound());
      while (lex_.is_punct(",")) {
        lex_.next();
        e.args.push_back(compound());
      }
    }
    lex_.expect(")");
    if (e.args.size() != want)
      lex_.fail(fn + " takes " + std::to_string(want) + " arguments here, not " +
                std::to_string(e.args.size()));
    return e;
  }

  Lexer& lex_;
};

std::vector<Expr> expr_list(Lexer& lex) {
  std::vector<Expr> out;
  ExprParser p(lex);
  out.push_back(p.parse());
  while (lex.is_punct(",")) {
    lex.next();
    out.push_back(p.parse());
  }
  return out;
}

// Strips a trailing ';' comment and surrounding blanks.
std::string code_of(const std::string& line) {
  std::string s = line.substr(0, line.find(';'));
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// Parses lines [i, end) into statements until a block closer (END or ELSE) at this level.
// Returns the closer's word ("" at the end of the program).
std::string parse_block(const std::string& prog, const std::vector<std::string>& lines, size_t& i,
                        std::vector<Statement>& out, int opened_line) {
  while (i < lines.size()) {
    const int line_no = static_cast<int>(i) + 2;
    const std::string text = code_of(lines[i]);
    ++i;
    if (text.empty()) continue;
    Lexer lex(prog, line_no, text);
    if (lex.peek().kind != Token::Kind::name) lex.fail("a statement starts with an instruction");
    std::string word = upper(lex.peek().text);
    if (word == "END" || word == "ELSE") {
      lex.next();
      lex.expect_end();
      if (opened_line == 0) lex.fail(word + " without FOR or IF");
      return word;
    }
    Statement st;
    st.line = line_no;
    st.text = text;
    st.word = word;
    lex.next();
    if (word == "CALL") {
      st.kind = Statement::Kind::call;
      st.target = lex.name("a program name");
      lex.expect("(");
      if (!lex.is_punct(")")) st.args = expr_list(lex);
      lex.expect(")");
    } else if (word == "SET") {
      st.kind = Statement::Kind::set;
      st.target = lex.name("a location variable");
      lex.expect("=");
      st.args.push_back(ExprParser(lex).parse());
    } else if (word == "FOR") {
      st.kind = Statement::Kind::for_loop;
      st.target = lex.name("a loop variable");
      lex.expect("=");
      st.args.push_back(ExprParser(lex).parse());
      lex.expect_word("TO");
      st.args.push_back(ExprParser(lex).parse());
      if (lex.is_word("STEP")) {
        lex.next();
        st.args.push_back(ExprParser(lex).parse());
      }
      lex.expect_end();
      if (parse_block(prog, lines, i, st.body, line_no) != "END")
        throw ProgramError(prog, line_no, "FOR without END");
      out.push_back(std::move(st));
      continue;
    } else if (word == "IF") {
      st.kind = Statement::Kind::if_then;
      st.args.push_back(ExprParser(lex).parse());
      lex.expect_word("THEN");
      lex.expect_end();
      std::string closer = parse_block(prog, lines, i, st.body, line_no);
      if (closer == "ELSE") closer = parse_block(prog, lines, i, st.orelse, line_no);
      if (closer != "END") throw ProgramError(prog, line_no, "IF without END");
      out.push_back(std::move(st));
      continue;
    } else if (word == "APPRO" || word == "APPROS") {
      st.kind = Statement::Kind::motion;
      st.args = expr_list(lex);
      if (st.args.size() != 2) lex.fail(word + " takes a location and a distance");
    } else if (word == "MOVE" || word == "MOVES") {
      st.kind = Statement::Kind::motion;
      st.args = expr_list(lex);
      if (st.args.size() != 1) lex.fail(word + " takes one location");
    } else if (word == "DEPART" || word == "DEPARTS") {
      st.kind = Statement::Kind::motion;
      st.args = expr_list(lex);
      if (st.args.size() != 1) lex.fail(word + " takes one distance");
    } else if (word == "OPENI" || word == "CLOSEI" || word == "RELAX") {
      st.kind = Statement::Kind::hand;
    } else if (word == "SPEED") {
      st.kind = Statement::Kind::speed;
      st.args = expr_list(lex);
    } else if (lex.is_punct("=")) {
      st.kind = Statement::Kind::assign;
      st.word = "=";
      st.target = lower(word);
      lex.next();
      st.args.push_back(ExprParser(lex).parse());
    } else {
      lex.fail("instruction " + word + " is not in the executed subset");
    }
    lex.expect_end();
    out.push_back(std::move(st));
  }
  return "";
}

}  // namespace

Program parse_program(const link::Program& source) {
  Program p;
  p.name = lower(source.name);
  std::string params = source.params;
  size_t start = 0;
  while (start <= params.size()) {
    size_t comma = params.find(',', start);
    if (comma == std::string::npos) comma = params.size();
    std::string name = code_of(params.substr(start, comma - start));
    if (!name.empty())
      p.params.push_back(lower(name));
    else if (comma < params.size())
      throw ProgramError(p.name, 1, "an empty parameter name");
    start = comma + 1;
  }
  size_t i = 0;
  parse_block(p.name, source.body, i, p.body, 0);
  return p;
}

std::vector<Program> parse_programs(const std::string& module_text) {
  std::vector<Program> out;
  for (const link::Program& p : link::parse_module(module_text)) out.push_back(parse_program(p));
  return out;
}

}  // namespace somaplan::val2
