#include "sstar_mission/lexer.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <string_view>
#include <system_error>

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
// By length (2 to 6 letters), so that a name is compared with at most four.
constexpr Keyword kKeywords2[] = {{"or", TokenKind::KwOr}};
constexpr Keyword kKeywords3[] = {{"end", TokenKind::KwEnd}, {"and", TokenKind::KwAnd}};
constexpr Keyword kKeywords4[] = {{"ends", TokenKind::KwEnds}, {"with", TokenKind::KwWith}};
constexpr Keyword kKeywords5[] = {{"start", TokenKind::KwStart},
                                  {"phase", TokenKind::KwPhase},
                                  {"while", TokenKind::KwWhile},
                                  {"after", TokenKind::KwAfter}};
constexpr Keyword kKeywords6[] = {{"ensure", TokenKind::KwEnsure},
                                  {"within", TokenKind::KwWithin},
                                  {"during", TokenKind::KwDuring},
                                  {"starts", TokenKind::KwStarts}};

// Character classes, by byte.
enum : uint8_t { kNameStart = 1, kNameChar = 2, kDigit = 4, kSpace = 8, kSingle = 16 };
constexpr std::array<uint8_t, 256> makeClasses() {
  std::array<uint8_t, 256> c{};
  for (int b = 'a'; b <= 'z'; ++b) c[b] = kNameStart | kNameChar;
  for (int b = 'A'; b <= 'Z'; ++b) c[b] = kNameStart | kNameChar;
  c['_'] = kNameStart | kNameChar;
  for (int b = '0'; b <= '9'; ++b) c[b] = kNameChar | kDigit;
  // std::isspace in the C locale.
  for (int b : {' ', '\t', '\n', '\v', '\f', '\r'}) c[b] = kSpace;
  // Punctuation that is one byte whatever follows it.
  for (int b : {';', ',', '(', ')', '[', ']', '{', '}', '.'}) c[b] = kSingle;
  return c;
}
constexpr std::array<uint8_t, 256> kClasses = makeClasses();
// The token of a kSingle byte.
constexpr std::array<TokenKind, 256> makeSingles() {
  std::array<TokenKind, 256> k{};
  for (auto& v : k) v = TokenKind::EndOfFile;
  k[';'] = TokenKind::Semicolon;
  k[','] = TokenKind::Comma;
  k['('] = TokenKind::LParen;
  k[')'] = TokenKind::RParen;
  k['['] = TokenKind::LBracket;
  k[']'] = TokenKind::RBracket;
  k['{'] = TokenKind::LBrace;
  k['}'] = TokenKind::RBrace;
  k['.'] = TokenKind::Dot;
  return k;
}
constexpr std::array<TokenKind, 256> kSingles = makeSingles();
bool is(char c, uint8_t cls) { return (kClasses[static_cast<unsigned char>(c)] & cls) != 0; }
bool isNameStart(char c) { return is(c, kNameStart); }
bool isNameChar(char c) { return is(c, kNameChar); }
bool isDigit(char c) { return is(c, kDigit); }
bool isSpace(char c) { return is(c, kSpace); }
char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; }

/// By length (0 to 6), the first letters of the keywords of that length, a
/// bit per letter: most names are rejected on these alone.
constexpr std::array<uint32_t, 7> makeFirstLetters() {
  std::array<uint32_t, 7> m{};
  auto add = [&m](const Keyword* k, size_t n, size_t len) {
    for (size_t i = 0; i < n; ++i) m[len] |= uint32_t{1} << (k[i].text[0] - 'a');
  };
  add(kKeywords2, std::size(kKeywords2), 2);
  add(kKeywords3, std::size(kKeywords3), 3);
  add(kKeywords4, std::size(kKeywords4), 4);
  add(kKeywords5, std::size(kKeywords5), 5);
  add(kKeywords6, std::size(kKeywords6), 6);
  return m;
}
constexpr std::array<uint32_t, 7> kFirstLetters = makeFirstLetters();

/// The keyword `word` spells, ignoring case when `fold`; null if none.
/// Keywords are 2 to 6 lower-case letters, so most names are rejected on
/// their length or first letter without comparing.
const Keyword* keyword(std::string_view word, bool fold) {
  if (word.size() < 2 || word.size() > 6) return nullptr;
  {
    const char c = fold ? lower(word[0]) : word[0];
    if (c < 'a' || c > 'z' || (kFirstLetters[word.size()] & (uint32_t{1} << (c - 'a'))) == 0)
      return nullptr;
  }
  const Keyword* first = nullptr;
  size_t n = 0;
  switch (word.size()) {
    case 2:
      first = kKeywords2, n = std::size(kKeywords2);
      break;
    case 3:
      first = kKeywords3, n = std::size(kKeywords3);
      break;
    case 4:
      first = kKeywords4, n = std::size(kKeywords4);
      break;
    case 5:
      first = kKeywords5, n = std::size(kKeywords5);
      break;
    case 6:
      first = kKeywords6, n = std::size(kKeywords6);
      break;
    default:
      return nullptr;
  }
  const char c0 = fold ? lower(word[0]) : word[0];
  for (const Keyword* k = first; k != first + n; ++k) {
    if (k->text[0] != c0) continue;
    bool same = true;
    for (size_t i = 1; i < word.size() && same; ++i)
      same = (fold ? lower(word[i]) : word[i]) == k->text[i];
    if (same) return k;
  }
  return nullptr;
}

/// `digits` (the number syntax above, without a unit) read exactly when it
/// is a plain decimal of at most 15 digits: the digits as an integer and the
/// power of ten are then exact doubles, so one division is correctly
/// rounded, the same value from_chars gives (Clinger's fast path). False for
/// anything else (an exponent, more digits).
bool plainDecimal(std::string_view digits, double& out) {
  static constexpr double kPow10[] = {1e0, 1e1, 1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15};
  size_t i = 0;
  const bool negative = !digits.empty() && digits[0] == '-';
  if (negative) i = 1;
  uint64_t m = 0;
  int count = 0, fraction = 0;
  bool dot = false;
  for (; i < digits.size(); ++i) {
    const char c = digits[i];
    if (c == '.') {
      dot = true;
      continue;
    }
    if (c < '0' || c > '9' || ++count > 15) return false;
    m = m * 10 + static_cast<uint64_t>(c - '0');
    fraction += dot;
  }
  if (count == 0) return false;
  double v = static_cast<double>(m);
  if (fraction > 0) v /= kPow10[fraction];
  out = negative ? -v : v;
  return true;
}

bool isValue(TokenKind k) {
  return k == TokenKind::Identifier || k == TokenKind::Number || k == TokenKind::RParen;
}

}  // namespace

Lexer::Lexer(const SourceFile& source, Diagnostics* diags, const LexerLimits& limits)
    : text_(source.text()), diags_(diags), limits_(limits) {}

inline void Lexer::make(Token& t, TokenKind kind, uint32_t begin) const {
  t.kind = kind;
  t.stopped = false;
  t.span = {begin, pos_};
  t.text = text_.substr(begin, pos_ - begin);
  t.number = 0;
  t.unit = {};
  t.unit_span = {};
}

void Lexer::finish(Token& t, uint32_t at, bool stopped) {
  ++count_;
  pos_ = at;
  make(eof_, TokenKind::EndOfFile, at);
  eof_.stopped = stopped;
  done_ = true;
  t = eof_;
}

void Lexer::next(Token& t) {
  if (done_) {
    t = eof_;
    return;
  }
  // The size is checked before the first token (finish() ends lexing then).
  if (count_ == 0 && text_.size() > limits_.max_input_bytes) {
    if (diags_) {
      diags_->error(Span::at(0), "mission is " + std::to_string(text_.size()) + " bytes; at most " +
                                     std::to_string(limits_.max_input_bytes) + " are accepted");
    }
    finish(t, 0, true);
    return;
  }
  const uint32_t size = static_cast<uint32_t>(text_.size());
  for (;;) {
    // Blanks inline; comments (and what follows them) in skipTrivia.
    while (pos_ < size && isSpace(text_[pos_])) ++pos_;
    if (pos_ < size && text_[pos_] == '/') skipTrivia();
    if (atEnd()) break;
    if (count_ >= limits_.max_tokens) {
      if (diags_) {
        diags_->error(Span::at(pos_),
                      "more than " + std::to_string(limits_.max_tokens) + " tokens; stopping here");
      }
      finish(t, size, true);
      return;
    }
    const char c = text_[pos_];
    if (is(c, kSingle)) {
      // Most tokens are one byte of punctuation: no call for them.
      const uint32_t begin = pos_++;
      make(t, kSingles[static_cast<unsigned char>(c)], begin);
    } else if (isNameStart(c)) {
      name(t);
    } else if (isDigit(c) || (c == '-' && isDigit(peek(1)) && !isValue(last_))) {
      number(t);
    } else if (!punctuation(t)) {
      continue;  // a stray byte, reported and skipped
    }
    ++count_;
    last_ = t.kind;
    return;
  }
  finish(t, size, false);
}

// Whitespace and comments: `// ...` to the end of the line, `/* ... */`.
void Lexer::skipTrivia() {
  for (;;) {
    const uint32_t size = static_cast<uint32_t>(text_.size());
    while (pos_ < size && isSpace(text_[pos_])) ++pos_;
    if (peek() == '/' && peek(1) == '/') {
      while (!atEnd() && text_[pos_] != '\n') ++pos_;
    } else if (peek() == '/' && peek(1) == '*') {
      const uint32_t begin = pos_;
      pos_ += 2;
      while (!atEnd() && !(text_[pos_] == '*' && peek(1) == '/')) ++pos_;
      if (atEnd()) {
        if (diags_) {
          diags_->error(Span{begin, begin + 2},
                        "unterminated comment: '*/' expected before the end of the file");
        }
        return;
      }
      pos_ += 2;
    } else {
      return;
    }
  }
}

void Lexer::name(Token& t) {
  const uint32_t begin = pos_;
  const uint32_t size = static_cast<uint32_t>(text_.size());
  while (pos_ < size && isNameChar(text_[pos_])) ++pos_;
  std::string_view word = text_.substr(begin, pos_ - begin);
  if (const Keyword* k = keyword(word, false)) return make(t, k->kind, begin);
  if (diags_) {
    // START and END are reported by the parser, which also recovers from them.
    if (const Keyword* k = keyword(word, true);
        k != nullptr && k->kind != TokenKind::KwStart && k->kind != TokenKind::KwEnd) {
      diags_->warning(Span{begin, pos_}, "'" + std::string(word) +
                                             "' is a name, not the keyword '" + k->text +
                                             "': keywords are lower case");
    }
    if (word.size() > limits_.max_name_length) {
      diags_->error(Span{begin, pos_},
                    "name is " + std::to_string(word.size()) + " characters long; at most " +
                        std::to_string(limits_.max_name_length) + " are allowed");
    }
  }
  make(t, TokenKind::Identifier, begin);
  if (t.text.size() > limits_.max_name_length) t.text = t.text.substr(0, limits_.max_name_length);
}

// number = ["-"] digits ["." digits] [("e"|"E") ["+"|"-"] digits] [unit]
// unit   = letters ["/" letters], right after the number (10cm, 45deg, 2s, 0.3m/s)
void Lexer::number(Token& t) {
  const uint32_t begin = pos_;
  if (peek() == '-') ++pos_;
  while (isDigit(peek())) ++pos_;
  if (peek() == '.' && isDigit(peek(1))) {
    ++pos_;
    while (isDigit(peek())) ++pos_;
  }
  if ((peek() == 'e' || peek() == 'E') &&
      (isDigit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && isDigit(peek(2))))) {
    pos_ += 2;
    while (isDigit(peek())) ++pos_;
  }
  const uint32_t digits_end = pos_;
  const std::string_view digits = text_.substr(begin, digits_end - begin);
  const uint32_t unit_begin = pos_;
  while (isNameChar(peek())) ++pos_;
  // A speed: 0.3m/s, 10deg/s ("/" then letters; "//" is a comment).
  if (pos_ > unit_begin && peek() == '/' && isNameStart(peek(1))) {
    ++pos_;
    while (isNameChar(peek())) ++pos_;
  }
  make(t, TokenKind::Number, begin);
  // from_chars reads exactly this syntax, correctly rounded like strtod, and
  // needs no NUL-terminated copy; out of range, strtod says what the value is
  // (inf, or a denormal or zero).
  if (!plainDecimal(digits, t.number)) {
    auto r = std::from_chars(digits.data(), digits.data() + digits.size(), t.number);
    if (r.ec != std::errc()) t.number = std::strtod(std::string(digits).c_str(), nullptr);
  }
  if (!std::isfinite(t.number)) {
    if (diags_) {
      diags_->error(Span{begin, digits_end},
                    "number '" + std::string(digits) + "' is out of range");
    }
    t.number = 0;
  }
  if (pos_ > unit_begin) {
    t.unit = text_.substr(unit_begin, pos_ - unit_begin);
    t.unit_span = {unit_begin, pos_};
    if (t.unit.size() > limits_.max_name_length) {
      if (diags_) {
        diags_->error(t.unit_span, "unit is " + std::to_string(t.unit.size()) + " characters long");
      }
      t.unit = t.unit.substr(0, limits_.max_name_length);
    }
  }
}

bool Lexer::punctuation(Token& out) {
  const uint32_t begin = pos_;
  const char c = peek();
  const char n = peek(1);
  auto one = [&](TokenKind k) {
    ++pos_;
    make(out, k, begin);
    return true;
  };
  auto two = [&](TokenKind k) {
    pos_ += 2;
    make(out, k, begin);
    return true;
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
      if (diags_) diags_->error(Span::at(begin), "unexpected '&': did you mean '&&'?");
      ++pos_;
      return false;
    case '|':
      if (n == '|') return two(TokenKind::OrOr);
      if (diags_) diags_->error(Span::at(begin), "unexpected '|': did you mean '||'?");
      ++pos_;
      return false;
    default:
      break;
  }
  // Anything else: one diagnostic for a run of unexpected bytes.
  while (!atEnd() && !isNameChar(peek()) && !isSpace(peek()) &&
         std::strchr(";,()[]{}!=<>&|/-.", peek()) == nullptr) {
    ++pos_;
  }
  if (pos_ == begin) ++pos_;
  if (diags_ == nullptr) return false;
  const auto byte = static_cast<unsigned char>(c);
  std::string what;
  if (byte >= 0x20 && byte < 0x7f) {
    what = std::string("unexpected character '") + c + "'";
  } else {
    static const char* hex = "0123456789abcdef";
    what = std::string("unexpected byte 0x") + hex[byte >> 4] + hex[byte & 15] +
           (byte >= 0x80 ? " (names and keywords are ASCII)" : "");
  }
  diags_->error(Span{begin, pos_}, what);
  return false;
}

std::vector<Token> lex(const SourceFile& source, Diagnostics& diags, const LexerLimits& limits) {
  Lexer lx(source, &diags, limits);
  std::vector<Token> out;
  // Reserved, not touched: a token takes at least two bytes of text on
  // average in any mission worth lexing, so this avoids regrowing (and
  // copying) a vector of millions of tokens.
  out.reserve(std::min(source.text().size() / 3 + 16, limits.max_tokens + 1));
  do {
    out.push_back(lx.next());
  } while (out.back().kind != TokenKind::EndOfFile);
  return out;
}

}  // namespace sstar::mission
