// The lexer of the S* mission language (thesis 3.1, appendix A; the grammar
// the compiler accepts is in docs/language.md).
//
// All lexer state is in one struct; the lexer never fails: an invalid
// character, an unterminated comment or an over-long name becomes a
// diagnostic and lexing goes on, so that one run reports every problem.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sstar_mission/diagnostics.h"

namespace sstar::mission {

enum class TokenKind : uint8_t {
  Identifier,  ///< a name word: behaviour, phase, while, representation, symbol
  Number,      ///< 10, 10.5, -3, 1e3, with an optional unit: 10cm, 45deg, 2s
  // Keywords.
  KwStart,
  KwEnd,
  KwPhase,
  KwWhile,
  KwEnsure,
  KwAnd,     ///< `and` (same as &&)
  KwOr,      ///< `or` (same as ||)
  KwWithin,  ///< connector words
  KwDuring,
  KwStarts,
  KwEnds,
  KwWith,
  KwAfter,
  // Punctuation.
  Semicolon,
  Comma,
  LParen,
  RParen,
  LBracket,
  RBracket,
  LBrace,
  RBrace,
  Dot,         ///< . (Representation.field)
  Bang,        ///< !
  AndAnd,      ///< &&
  OrOr,        ///< ||
  EqualEqual,  ///< ==
  Equal,       ///< = (same as ==)
  NotEqual,    ///< !=
  Less,
  LessEqual,
  Greater,
  GreaterEqual,
  EndOfFile,
};

const char* tokenKindName(TokenKind k);
/// How the token is written, for messages ("';'", "'starts'", "a name").
std::string describe(TokenKind k);

/// One token. Its text views the SourceFile's text (no copy: a big mission
/// has millions of tokens), so the source must outlive its tokens.
struct Token {
  TokenKind kind = TokenKind::EndOfFile;
  /// EndOfFile: lexing stopped at a limit (input size, token count), not at
  /// the end of the text; what the parser finds missing there is no error.
  bool stopped = false;
  Span span;
  std::string_view text;  ///< the source text (names as written; over-long ones truncated)
  double number = 0;      ///< Number: the value as written, before units
  std::string_view unit;  ///< Number: the unit suffix ("" = none)
  Span unit_span;         ///< Number: where the unit is
};

struct LexerLimits {
  size_t max_input_bytes = 64u << 20;  ///< 64 MiB
  size_t max_name_length = 256;
  size_t max_tokens = 16u << 20;
};

/// Splits `source` into tokens (ending with EndOfFile). Problems go to
/// `diags`; the returned tokens stay usable for parsing (an invalid
/// character is skipped, an over-long name is kept, truncated).
std::vector<Token> lex(const SourceFile& source, Diagnostics& diags,
                       const LexerLimits& limits = {});

/// The same tokens as lex(), one at a time: the parser pulls them as it goes,
/// so the tokens of a big mission never all exist at once (a vector of
/// millions of tokens is mostly the cost of fresh memory). lex() is a Lexer
/// run to the end.
class Lexer {
 public:
  /// `diags` may be null: problems are then not reported (a second pass over
  /// a text whose problems a first pass has reported already).
  Lexer(const SourceFile& source, Diagnostics* diags, const LexerLimits& limits = {});
  /// The next token; EndOfFile, at the end, again on every later call.
  Token next() {
    Token t;
    next(t);
    return t;
  }
  /// The same, into `t` (the parser lexes straight into its token buffer).
  void next(Token& t);
  /// Tokens returned so far, EndOfFile included.
  size_t count() const { return count_; }

 private:
  bool atEnd() const { return pos_ >= text_.size(); }
  char peek(uint32_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }
  void make(Token& t, TokenKind kind, uint32_t begin) const;
  void skipTrivia();
  void name(Token& t);
  void number(Token& t);
  /// A punctuation token, or false after a stray byte (reported and skipped).
  bool punctuation(Token& t);
  /// Ends lexing: the EndOfFile token at `at` (`stopped` at a limit), into t.
  void finish(Token& t, uint32_t at, bool stopped);

  std::string_view text_;
  Diagnostics* diags_;
  LexerLimits limits_;
  uint32_t pos_ = 0;
  size_t count_ = 0;
  TokenKind last_ = TokenKind::EndOfFile;  ///< the kind of the token before, if any
  bool done_ = false;
  Token eof_;
};

}  // namespace sstar::mission
