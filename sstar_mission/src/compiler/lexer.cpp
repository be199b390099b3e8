#include "sstar_mission/lexer.h"

#include <algorithm>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace sstar::mission {

const char* tokenKindName(TokenKind k) {
  switch (k) {
    case TokenKind::Identifier:
      return "identifier";
    case TokenKind::Number:
      return "number";
    case TokenKind::KwStart:
      return "start";
    case TokenKind::KwEnd:
      return "end";
    case TokenKind::KwPhase:
      return "phase";
    case TokenKind::KwWhile:
      return "while";
    case TokenKind::KwEnsure:
      return "ensure";
    case TokenKind::KwAnd:
      return "and";
    case TokenKind::KwOr:
      return "or";
    case TokenKind::KwWithin:
      return "within";
    case TokenKind::KwDuring:
      return "during";
    case TokenKind::KwStarts:
      return "starts";
    case TokenKind::KwEnds:
      return "ends";
    case TokenKind::KwWith:
      return "with";
    case TokenKind::KwAfter:
      return "after";
    case TokenKind::Semicolon:
      return ";";
    case TokenKind::Comma:
      return ",";
    case TokenKind::LParen:
      return "(";
    case TokenKind::RParen:
      return ")";
    case TokenKind::LBracket:
      return "[";
    case TokenKind::RBracket:
      return "]";
    case TokenKind::LBrace:
      return "{";
    case TokenKind::RBrace:
      return "}";
    case TokenKind::Dot:
      return ".";
    case TokenKind::Bang:
      return "!";
    case TokenKind::AndAnd:
      return "&&";
    case TokenKind::OrOr:
      return "||";
    case TokenKind::EqualEqual:
      return "==";
    case TokenKind::Equal:
      return "=";
    case TokenKind::NotEqual:
      return "!=";
    case TokenKind::Less:
      return "<";
    case TokenKind::LessEqual:
      return "<=";
    case TokenKind::Greater:
      return ">";
    case TokenKind::GreaterEqual:
      return ">=";
    case TokenKind::EndOfFile:
      return "end of file";
  }
  return "?";
}

std::string describe(TokenKind k) {
  switch (k) {
    case TokenKind::Identifier:
      return "a name";
    case TokenKind::Number:
      return "a number";
    case TokenKind::EndOfFile:
      return "the end of the file";
    default:
      return std::string("'") + tokenKindName(k) + "'";
  }
}

namespace {

struct Keyword {
  const char* text;
  TokenKind kind;
};
constexpr Keyword kKeywords[] = {
    {"start", TokenKind::KwStart},   {"end", TokenKind::KwEnd},
    {"phase", TokenKind::KwPhase},   {"while", TokenKind::KwWhile},
    {"ensure", TokenKind::KwEnsure}, {"and", TokenKind::KwAnd},
    {"or", TokenKind::KwOr},         {"within", TokenKind::KwWithin},
    {"during", TokenKind::KwDuring}, {"starts", TokenKind::KwStarts},
    {"ends", TokenKind::KwEnds},     {"with", TokenKind::KwWith},
    {"after", TokenKind::KwAfter},
};

bool isNameStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool isNameChar(char c) { return isNameStart(c) || (c >= '0' && c <= '9'); }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

/// All lexer state.
struct Lexer {
  const SourceFile& src;
  std::string_view text;
  Diagnostics& diags;
  const LexerLimits& limits;
  uint32_t pos = 0;
  std::vector<Token> out;

  char peek(uint32_t ahead = 0) const {
    return pos + ahead < text.size() ? text[pos + ahead] : '\0';
  }
  bool atEnd() const { return pos >= text.size(); }

  void push(TokenKind kind, uint32_t begin) {
    Token t;
    t.kind = kind;
    t.span = {begin, pos};
    t.text = text.substr(begin, pos - begin);
    out.push_back(std::move(t));
  }

  // Whitespace and comments: `// ...` to the end of the line, `/* ... */`.
  void skipTrivia() {
    for (;;) {
      while (!atEnd() && std::isspace(static_cast<unsigned char>(peek())) != 0) ++pos;
      if (peek() == '/' && peek(1) == '/') {
        while (!atEnd() && peek() != '\n') ++pos;
      } else if (peek() == '/' && peek(1) == '*') {
        uint32_t begin = pos;
        pos += 2;
        while (!atEnd() && !(peek() == '*' && peek(1) == '/')) ++pos;
        if (atEnd()) {
          diags.error(Span{begin, begin + 2},
                      "unterminated comment: '*/' expected before the end of the file");
          return;
        }
        pos += 2;
      } else {
        return;
      }
    }
  }

  /// The keyword `word` spells, ignoring case when `fold`; null if none.
  /// Keywords are 2 to 6 lower-case letters, so most names are rejected on
  /// their length or first letter without comparing.
  static const Keyword* keyword(std::string_view word, bool fold) {
    if (word.size() < 2 || word.size() > 6) return nullptr;
    auto lower = [](char c) {
      return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
    };
    char first = fold ? lower(word[0]) : word[0];
    for (const auto& k : kKeywords) {
      if (k.text[0] != first || std::strlen(k.text) != word.size()) continue;
      bool same = true;
      for (size_t i = 1; i < word.size() && same; ++i)
        same = (fold ? lower(word[i]) : word[i]) == k.text[i];
      if (same) return &k;
    }
    return nullptr;
  }

  void name() {
    uint32_t begin = pos;
    while (isNameChar(peek())) ++pos;
    std::string_view word = text.substr(begin, pos - begin);
    if (const Keyword* k = keyword(word, false)) {
      push(k->kind, begin);
      return;
    }
    // START and END are reported by the parser, which also recovers from them.
    if (const Keyword* k = keyword(word, true);
        k != nullptr && k->kind != TokenKind::KwStart && k->kind != TokenKind::KwEnd) {
      diags.warning(Span{begin, pos}, "'" + std::string(word) + "' is a name, not the keyword '" +
                                          k->text + "': keywords are lower case");
    }
    if (word.size() > limits.max_name_length) {
      diags.error(Span{begin, pos}, "name is " + std::to_string(word.size()) +
                                        " characters long; at most " +
                                        std::to_string(limits.max_name_length) + " are allowed");
    }
    push(TokenKind::Identifier, begin);
    if (out.back().text.size() > limits.max_name_length)
      out.back().text = out.back().text.substr(0, limits.max_name_length);
  }

  // number = ["-"] digits ["." digits] [("e"|"E") ["+"|"-"] digits] [unit]
  // unit   = letters ["/" letters], right after the number (10cm, 45deg, 2s, 0.3m/s)
  void number() {
    uint32_t begin = pos;
    if (peek() == '-') ++pos;
    while (isDigit(peek())) ++pos;
    if (peek() == '.' && isDigit(peek(1))) {
      ++pos;
      while (isDigit(peek())) ++pos;
    }
    if ((peek() == 'e' || peek() == 'E') &&
        (isDigit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && isDigit(peek(2))))) {
      pos += 2;
      while (isDigit(peek())) ++pos;
    }
    uint32_t digits_end = pos;
    std::string digits(text.substr(begin, digits_end - begin));
    uint32_t unit_begin = pos;
    while (isNameChar(peek())) ++pos;
    // A speed: 0.3m/s, 10deg/s ("/" then letters; "//" is a comment).
    if (pos > unit_begin && peek() == '/' && isNameStart(peek(1))) {
      ++pos;
      while (isNameChar(peek())) ++pos;
    }
    push(TokenKind::Number, begin);
    Token& t = out.back();
    t.number = std::strtod(digits.c_str(), nullptr);
    if (!std::isfinite(t.number)) {
      diags.error(Span{begin, digits_end}, "number '" + digits + "' is out of range");
      t.number = 0;
    }
    if (pos > unit_begin) {
      t.unit = text.substr(unit_begin, pos - unit_begin);
      t.unit_span = {unit_begin, pos};
      if (t.unit.size() > limits.max_name_length) {
        diags.error(t.unit_span, "unit is " + std::to_string(t.unit.size()) + " characters long");
        t.unit = t.unit.substr(0, limits.max_name_length);
      }
    }
  }

  bool previousIsValue() const {
    if (out.empty()) return false;
    TokenKind k = out.back().kind;
    return k == TokenKind::Identifier || k == TokenKind::Number || k == TokenKind::RParen;
  }

  void punctuation() {
    uint32_t begin = pos;
    char c = peek();
    char n = peek(1);
    auto one = [&](TokenKind k) {
      ++pos;
      push(k, begin);
    };
    auto two = [&](TokenKind k) {
      pos += 2;
      push(k, begin);
    };
    switch (c) {
      case ';':
        return one(TokenKind::Semicolon);
      case ',':
        return one(TokenKind::Comma);
      case '(':
        return one(TokenKind::LParen);
      case ')':
        return one(TokenKind::RParen);
      case '[':
        return one(TokenKind::LBracket);
      case ']':
        return one(TokenKind::RBracket);
      case '{':
        return one(TokenKind::LBrace);
      case '}':
        return one(TokenKind::RBrace);
      case '.':
        return one(TokenKind::Dot);
      case '!':
        return n == '=' ? two(TokenKind::NotEqual) : one(TokenKind::Bang);
      case '=':
        return n == '=' ? two(TokenKind::EqualEqual) : one(TokenKind::Equal);
      case '<':
        return n == '=' ? two(TokenKind::LessEqual) : one(TokenKind::Less);
      case '>':
        return n == '=' ? two(TokenKind::GreaterEqual) : one(TokenKind::Greater);
      case '&':
        if (n == '&') return two(TokenKind::AndAnd);
        diags.error(Span::at(begin), "unexpected '&': did you mean '&&'?");
        ++pos;
        return;
      case '|':
        if (n == '|') return two(TokenKind::OrOr);
        diags.error(Span::at(begin), "unexpected '|': did you mean '||'?");
        ++pos;
        return;
      default:
        break;
    }
    // Anything else: one diagnostic for a run of unexpected bytes.
    while (!atEnd() && !isNameChar(peek()) &&
           std::isspace(static_cast<unsigned char>(peek())) == 0 &&
           std::strchr(";,()[]{}!=<>&|/-.", peek()) == nullptr) {
      ++pos;
    }
    if (pos == begin) ++pos;
    auto byte = static_cast<unsigned char>(c);
    std::string what;
    if (byte >= 0x20 && byte < 0x7f) {
      what = std::string("unexpected character '") + c + "'";
    } else {
      static const char* hex = "0123456789abcdef";
      what = std::string("unexpected byte 0x") + hex[byte >> 4] + hex[byte & 15] +
             (byte >= 0x80 ? " (names and keywords are ASCII)" : "");
    }
    diags.error(Span{begin, pos}, what);
  }

  void run() {
    if (text.size() > limits.max_input_bytes) {
      diags.error(Span::at(0), "mission is " + std::to_string(text.size()) + " bytes; at most " +
                                   std::to_string(limits.max_input_bytes) + " are accepted");
      pos = 0;
      push(TokenKind::EndOfFile, 0);
      return;
    }
    for (;;) {
      skipTrivia();
      if (atEnd()) break;
      if (out.size() >= limits.max_tokens) {
        diags.error(Span::at(pos),
                    "more than " + std::to_string(limits.max_tokens) + " tokens; stopping here");
        break;
      }
      char c = peek();
      if (isNameStart(c)) {
        name();
      } else if (isDigit(c) || (c == '-' && isDigit(peek(1)) && !previousIsValue())) {
        number();
      } else {
        punctuation();
      }
    }
    uint32_t end = static_cast<uint32_t>(text.size());
    pos = end;
    push(TokenKind::EndOfFile, end);
  }
};

}  // namespace

std::vector<Token> lex(const SourceFile& source, Diagnostics& diags, const LexerLimits& limits) {
  Lexer lx{source, source.text(), diags, limits, 0, {}};
  // Reserved, not touched: a token takes at least two bytes of text on
  // average in any mission worth lexing, so this avoids regrowing (and
  // copying) a vector of millions of tokens.
  lx.out.reserve(std::min(source.text().size() / 3 + 16, limits.max_tokens + 1));
  lx.run();
  return std::move(lx.out);
}

}  // namespace sstar::mission
