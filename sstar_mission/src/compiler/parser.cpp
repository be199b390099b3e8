// Recursive-descent parser for the S* mission language; the grammar it
// implements is in docs/language.md (keep the two in step).
#include "sstar_mission/parser.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <memory>
#include <unordered_set>

namespace sstar::mission {

namespace ast {

void* Arena::grow(size_t size, size_t align) {
  // Chunks grow with the tree, up to 1 MiB: small enough that malloc serves
  // them from its heap once the process has freed one (its mmap threshold
  // rises to the largest block freed), so a long-running process reuses the
  // memory. A node bigger than a chunk gets one of its own.
  size_t chunk = std::min<size_t>(size_t{1} << 20, std::max<size_t>(4096, bytes_ / 2));
  chunk = std::max(chunk, size + align);
  chunks_.emplace_back(new char[chunk]);  // not zeroed: every node is constructed in it
  bytes_ += chunk;
  at_ = chunks_.back().get();
  end_ = at_ + chunk;
  const uintptr_t at = (reinterpret_cast<uintptr_t>(at_) + align - 1) & ~(uintptr_t{align} - 1);
  at_ = reinterpret_cast<char*>(at + size);
  return reinterpret_cast<void*>(at);
}

std::string Name::text() const {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ' ';
    out += w;
  }
  return out;
}

const char* connectorText(Connector c) {
  switch (c) {
    case Connector::StartsWith:
      return "starts with";
    case Connector::Within:
      return "within";
    case Connector::During:
      return "during";
    case Connector::StartsAfter:
      return "starts after";
    case Connector::EndsWith:
      return "ends with";
    case Connector::EndsDuring:
      return "ends during";
  }
  return "?";
}

const char* opText(Predicate::Op op) {
  switch (op) {
    case Predicate::Op::Eq:
      return "==";
    case Predicate::Op::Ne:
      return "!=";
    case Predicate::Op::Lt:
      return "<";
    case Predicate::Op::Le:
      return "<=";
    case Predicate::Op::Gt:
      return ">";
    case Predicate::Op::Ge:
      return ">=";
  }
  return "?";
}

}  // namespace ast

namespace {

using namespace ast;

bool isComparison(TokenKind k) {
  switch (k) {
    case TokenKind::EqualEqual:
    case TokenKind::Equal:
    case TokenKind::NotEqual:
    case TokenKind::Less:
    case TokenKind::LessEqual:
    case TokenKind::Greater:
    case TokenKind::GreaterEqual:
      return true;
    default:
      return false;
  }
}

Predicate::Op comparisonOp(TokenKind k) {
  switch (k) {
    case TokenKind::NotEqual:
      return Predicate::Op::Ne;
    case TokenKind::Less:
      return Predicate::Op::Lt;
    case TokenKind::LessEqual:
      return Predicate::Op::Le;
    case TokenKind::Greater:
      return Predicate::Op::Gt;
    case TokenKind::GreaterEqual:
      return Predicate::Op::Ge;
    default:
      return Predicate::Op::Eq;
  }
}

/// The parser's tokens: a vector's, or pulled from a Lexer as the parser
/// needs them. Pulled tokens live in chunks that are recycled once the
/// parser is a whole chunk past them, so a big mission's tokens never exist
/// all at once, while a reference to a token the parser has just read stays
/// valid until it has read hundreds more.
class TokenBuffer {
 public:
  /// `tokens` must end with EndOfFile.
  explicit TokenBuffer(const std::vector<Token>& tokens)
      : vector_(tokens.data()), size_(tokens.size()) {}
  explicit TokenBuffer(Lexer& lexer) : lexer_(&lexer) {}
  TokenBuffer(const TokenBuffer&) = delete;
  TokenBuffer& operator=(const TokenBuffer&) = delete;

  // The parser asks for a token several times per token, so the common case
  // (a streamed token already lexed) is inline and one comparison; the rest
  // (a vector's tokens, lexing more) is out of line. For a vector, end_
  // stays 0, so every call takes the slow path.

  /// Token k; past the end, the EndOfFile token.
  const Token& at(size_t k) {
    if (k < end_) return chunks_[k >> kShift][k & kMask];
    return slowAt(k);
  }
  /// Whether token k is the last one (the parser never moves past it).
  bool last(size_t k) {
    if (k + 1 < end_) return false;
    return slowLast(k);
  }
  /// The parser is at token k and never looks back more than one token:
  /// chunks wholly before the one before k's can be reused. What may be
  /// released changes only when k enters a new chunk.
  void release(size_t k) {
    if ((k & kMask) == 0) slowRelease(k);
  }
  /// Lexes the rest of the text, so that the lexer reports every problem
  /// even where the parser stopped reading.
  void drain() {
    if (lexer_ == nullptr || eof_) return;
    Token t;
    do {
      lexer_->next(t);
    } while (t.kind != TokenKind::EndOfFile);
    eof_ = true;
  }

 private:
  static constexpr size_t kShift = 8;
  static constexpr size_t kChunk = size_t{1} << kShift;
  static constexpr size_t kMask = kChunk - 1;

  __attribute__((noinline)) const Token& slowAt(size_t k) {
    if (vector_ != nullptr) return vector_[std::min(k, size_ - 1)];
    if (k >= end_) {
      if (!pull(k)) k = end_ - 1;  // the EndOfFile token
    }
    return chunks_[k >> kShift][k & kMask];
  }
  __attribute__((noinline)) bool slowLast(size_t k) {
    if (vector_ != nullptr) return k + 1 >= size_;
    if (k + 1 >= end_) pull(k + 1);
    return k + 1 >= end_;
  }
  void slowRelease(size_t k) {
    if (vector_ != nullptr) return;
    const size_t keep = (k >> kShift) == 0 ? 0 : (k >> kShift) - 1;
    while (first_live_ < keep) {
      free_.push_back(std::move(chunks_[first_live_]));
      ++first_live_;
    }
  }

  /// Lexes up to token k, and on to the end of its chunk (the lexer runs a
  /// chunk at a time, and at() and last() find the tokens inline); false if
  /// the text ends before token k.
  bool pull(size_t k) {
    while (end_ <= k || (end_ & kMask) != 0) {
      if (eof_) return end_ > k;
      if ((end_ & kMask) == 0) {
        if (free_.empty()) {
          chunks_.push_back(std::make_unique<Token[]>(kChunk));
        } else {
          chunks_.push_back(std::move(free_.back()));
          free_.pop_back();
        }
      }
      Token& t = chunks_[end_ >> kShift][end_ & kMask];
      lexer_->next(t);
      ++end_;
      if (t.kind == TokenKind::EndOfFile) eof_ = true;
    }
    return true;
  }

  const Token* vector_ = nullptr;
  size_t size_ = 0;
  Lexer* lexer_ = nullptr;
  std::vector<std::unique_ptr<Token[]>> chunks_;  ///< by chunk number; null once reused
  std::vector<std::unique_ptr<Token[]>> free_;
  size_t first_live_ = 0;
  size_t end_ = 0;  ///< tokens pulled so far
  bool eof_ = false;
};

class Parser {
 public:
  /// `tokens` ends with EndOfFile. `prescan`, if set, is lexed again (without
  /// diagnostics) the first time the parser needs the names the file defines.
  Parser(TokenBuffer& tokens, const SourceFile* prescan, const LexerLimits& lexer,
         Diagnostics& diags, const ParserLimits& limits)
      : toks_(tokens),
        prescan_(prescan),
        lexer_limits_(lexer),
        diags_(diags),
        limits_(limits),
        arena_(std::make_shared<Arena>()) {}

  /// The whole file, with the arena and counts the tree needs.
  Mission parse() {
    Mission m = mission();
    m.stopped = peek().kind == TokenKind::EndOfFile && peek().stopped;
    m.arena = arena_;
    m.calls = calls_;
    m.uses = uses_;
    m.definitions = definitions_;
    return m;
  }

  Mission mission() {
    Mission m;
    while (!aborted_ && (at(TokenKind::KwPhase) || at(TokenKind::KwWhile))) {
      Definition def;
      if (at(TokenKind::KwPhase)) {
        def.phase = phase();
      } else {
        def.while_block = whileBlock();
      }
      if (def.phase || def.while_block) m.declarations.push_back(std::move(def));
      accept(TokenKind::Semicolon);
    }
    if (aborted_) return m;
    if (at(TokenKind::KwStart)) {
      m.start_kw = advance().span;
    } else if (caseless("start")) {
      error(peek().span, "expected 'start', found '" + std::string(peek().text) +
                             "': keywords are lower case");
      m.start_kw = advance().span;
    } else {
      Diagnostic& d = error(peek().span, "expected 'start', found " + found());
      Diagnostics::note(d, peek().span,
                        "a mission is optional phase and while definitions, then 'start ... end'");
      // Resume at a later 'start' if there is one; otherwise read on as the body.
      size_t k = pos_;
      while (tok(k).kind != TokenKind::EndOfFile && tok(k).kind != TokenKind::KwStart) ++k;
      if (tok(k).kind == TokenKind::KwStart) {
        pos_ = k;
        m.start_kw = advance().span;
      } else {
        m.start_kw = peek().span;
      }
    }
    m.body = sequence(TokenKind::KwEnd);
    if (aborted_) return m;
    if (at(TokenKind::KwEnd)) {
      m.end_kw = advance().span;
      m.complete = true;
    } else if (caseless("end")) {
      error(peek().span, "expected 'end', found '" + std::string(peek().text) +
                             "': keywords are lower case");
      m.end_kw = advance().span;
    } else {
      Diagnostic& d = error(peek().span, "expected 'end' to finish the mission, found " +
                                                    found());
      Diagnostics::note(d, m.start_kw, "the mission's 'start' is here");
    }
    if (!at(TokenKind::EndOfFile)) {
      error(peek().span, "unexpected " + found() +
                                    " after 'end': a mission file has one 'start ... end', "
                                    "with definitions before it");
    }
    return m;
  }

 private:
  // --- tokens ---------------------------------------------------------------
  const Token& tok(size_t k) const { return toks_.at(k); }
  const Token& peek(size_t ahead = 0) const { return tok(pos_ + ahead); }
  bool at(TokenKind k) const { return peek().kind == k; }
  const Token& advance() {
    const Token& t = peek();
    if (!toks_.last(pos_)) {
      ++pos_;
      toks_.release(pos_);
    }
    return t;
  }
  bool accept(TokenKind k) {
    if (!at(k)) return false;
    advance();
    return true;
  }
  /// The current token is a name that spells `keyword` in another case.
  bool caseless(const char* keyword) const {
    const Token& t = peek();
    if (t.kind != TokenKind::Identifier || t.text.size() != std::strlen(keyword)) return false;
    for (size_t i = 0; i < t.text.size(); ++i) {
      if (std::tolower(static_cast<unsigned char>(t.text[i])) != keyword[i]) return false;
    }
    return true;
  }

  /// Where a missing token goes: just after the previous token.
  Span afterPrevious() const {
    if (pos_ == 0) return Span::at(peek().span.begin);
    return Span::at(tok(pos_ - 1).span.end);
  }
  std::string found() const {
    const Token& t = peek();
    switch (t.kind) {
      case TokenKind::Identifier:
        return "'" + std::string(t.text) + "'";
      case TokenKind::Number:
        return "the number '" + std::string(t.text) + "'";
      default:
        return describe(t.kind);
    }
  }
  /// Source text of a span, on one line and at most 40 characters.
  std::string quote(Span s) const {
    std::string_view text = diags_.source().slice(s);
    std::string out;
    bool space = false;
    for (char c : text) {
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        space = !out.empty();
        continue;
      }
      if (space) out += ' ';
      space = false;
      out += c;
    }
    if (out.size() > 40) out = out.substr(0, 37) + "...";
    return "'" + out + "'";
  }

  /// A syntax error; once parsing has stopped at the nesting bound, the
  /// unwinding produces no further (meaningless) errors. Nor does what is
  /// missing where the lexer stopped at a limit (which it reported): the
  /// text goes on there. An error about what was read before (a predicate
  /// that ends there) is still one.
  Diagnostic& error(Span span, std::string message) {
    if (aborted_ || (peek().kind == TokenKind::EndOfFile && peek().stopped &&
                     span.begin >= afterPrevious().begin)) {
      discarded_ = Diagnostic{};
      return discarded_;
    }
    return diags_.error(span, std::move(message));
  }

  // --- nesting bound ----------------------------------------------------------
  struct Depth {
    explicit Depth(Parser& p) : p_(p) {
      if (++p_.depth_ > p_.limits_.max_depth && !p_.aborted_) {
        p_.diags_.error(p_.peek().span,
                        "the mission nests lists, connectors, blocks and parentheses more than " +
                            std::to_string(p_.limits_.max_depth) +
                            " levels deep; the compiler stops reading it here");
        p_.aborted_ = true;
      }
    }
    ~Depth() { --p_.depth_; }
    bool ok() const { return !p_.aborted_; }
    Parser& p_;
  };

  // --- recovery ----------------------------------------------------------------
  /// Skips at least one token, then to just past the next ';' at this level,
  /// or to a '}', 'end' or the end of the file.
  void skipStatement() {
    int nesting = 0;
    bool first = true;
    while (!at(TokenKind::EndOfFile)) {
      TokenKind k = peek().kind;
      if (!first && nesting == 0 && (k == TokenKind::RBrace || k == TokenKind::KwEnd)) return;
      if (k == TokenKind::LBrace) ++nesting;
      if (k == TokenKind::RBrace && nesting > 0) --nesting;
      advance();
      first = false;
      if (k == TokenKind::Semicolon && nesting == 0) return;
    }
  }

  static bool startsElement(TokenKind k) {
    return k == TokenKind::Identifier || k == TokenKind::LBracket || k == TokenKind::LParen ||
           k == TokenKind::KwPhase || k == TokenKind::KwWhile;
  }
  static bool juxtaposable(const Element& e) {
    return e.kind == Element::Kind::Use || e.kind == Element::Kind::Phase ||
           e.kind == Element::Kind::While;
  }

  // --- sequences ----------------------------------------------------------------
  Sequence sequence(TokenKind stop) {
    Sequence seq;
    seq.span = Span{peek().span.begin, peek().span.begin};
    const size_t base = element_stack_.size();
    const Element* previous = nullptr;
    bool need_separator = false;
    bool semicolon = false;
    while (!aborted_) {
      if (accept(TokenKind::Semicolon)) {
        need_separator = false;
        semicolon = previous != nullptr;
        continue;
      }
      if (at(stop) || at(TokenKind::EndOfFile)) break;
      if (stop == TokenKind::KwEnd && caseless("end") && peek(1).kind == TokenKind::EndOfFile) break;
      if (at(TokenKind::KwEnd) || at(TokenKind::RBrace)) {
        if (stop == TokenKind::RBrace) break;  // the caller reports the missing '}'
        error(peek().span, "unexpected '}' with no '{' open");
        advance();
        continue;
      }
      if (!startsElement(peek().kind)) {
        error(peek().span,
                     "expected a behaviour, a phase or a while, found " + found());
        skipStatement();
        need_separator = false;
        continue;
      }
      if (need_separator && previous != nullptr) {
        Diagnostic& d = error(
            afterPrevious(), "expected ';' or a temporal connector after " +
                                 quote(previous->span) + ", found " + found());
        Diagnostics::note(d, previous->span,
                          "only a phase or while use or a definition may be followed by the "
                          "next step without ';'");
      }
      ElementPtr e = chain();
      if (!e) {
        skipStatement();
        need_separator = false;
        continue;
      }
      need_separator = !juxtaposable(*e);
      e->after_semicolon = semicolon;
      semicolon = false;
      seq.span.end = e->span.end;
      element_stack_.push_back(e);
      previous = e;
    }
    seq.items = takeElements(base);
    return seq;
  }

  std::optional<Connector> connector(Span& where, const Number*& delay) {
    const Token& t = peek();
    where = t.span;
    switch (t.kind) {
      case TokenKind::KwWithin:
        advance();
        return Connector::Within;
      case TokenKind::KwDuring:
        advance();
        return Connector::During;
      case TokenKind::KwStarts:
        advance();
        if (at(TokenKind::KwWith)) {
          where = where.to(advance().span);
          return Connector::StartsWith;
        }
        if (at(TokenKind::KwAfter)) {
          where = where.to(advance().span);
          if (at(TokenKind::Number)) {
            const Token& n = advance();
            delay = arena_->make<Number>(n.number, n.unit, n.span, n.unit_span);
          }
          return Connector::StartsAfter;
        }
        error(peek().span, "expected 'with' or 'after' after 'starts', found " + found());
        return Connector::StartsWith;
      case TokenKind::KwEnds:
        advance();
        if (at(TokenKind::KwWith)) {
          where = where.to(advance().span);
          return Connector::EndsWith;
        }
        if (at(TokenKind::KwDuring)) {
          where = where.to(advance().span);
          return Connector::EndsDuring;
        }
        error(peek().span, "expected 'with' or 'during' after 'ends', found " + found());
        return Connector::EndsWith;
      case TokenKind::KwWith:
      case TokenKind::KwAfter:
        error(t.span, "'" + std::string(t.text) +
                                 "' is part of a connector: 'starts with', 'starts after', "
                                 "'ends with'");
        advance();
        return Connector::StartsWith;
      default:
        return std::nullopt;
    }
  }

  /// atom { connector atom }, left-associative.
  ElementPtr chain() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    ElementPtr lhs = atom();
    if (!lhs) return nullptr;
    for (;;) {
      Span where;
      const Number* delay = nullptr;
      auto c = connector(where, delay);
      if (!c) break;
      if (!startsElement(peek().kind)) {
        error(peek().span, std::string("expected a behaviour, a phase or a while after '") +
                                      connectorText(*c) + "', found " + found());
        return lhs;
      }
      ElementPtr rhs = atom();
      if (!rhs) return lhs;
      Element* bin = newElement();
      bin->kind = Element::Kind::Binary;
      bin->connector = *c;
      bin->group.connector_span = where;
      bin->group.delay = delay;
      bin->span = lhs->span.to(rhs->span);
      ElementPtr both[] = {lhs, rhs};
      bin->group.items = List<ElementPtr>(arena_->copy(both, 2), 2);
      lhs = bin;
    }
    return lhs;
  }

  bool isDefinedName(const Token& t) {
    if (t.kind != TokenKind::Identifier) return false;
    if (!prescanned_) prescanDefinitions();
    return defined_.count(t.text) != 0;
  }

  /// Every name the file defines, wherever: a bare word that is one of them
  /// is a phase or while use, which is how `WHERE_AM_I MAKE_PANORAMA` is
  /// told apart from a multi-word behaviour name. Only a name followed by
  /// another name needs this, so a streamed file is lexed a second time
  /// (quietly: the first pass reports its problems) only when one does.
  void prescanDefinitions() {
    prescanned_ = true;
    auto note = [&](const Token& before, const Token& t) {
      if ((before.kind == TokenKind::KwPhase || before.kind == TokenKind::KwWhile) &&
          t.kind == TokenKind::Identifier) {
        defined_.insert(t.text);
      }
    };
    if (prescan_ == nullptr) {
      for (size_t k = 0; !toks_.last(k); ++k) note(toks_.at(k), toks_.at(k + 1));
      return;
    }
    Lexer lx(*prescan_, nullptr, lexer_limits_);
    Token before = lx.next();
    while (before.kind != TokenKind::EndOfFile) {
      Token t = lx.next();
      note(before, t);
      before = t;
    }
  }

  /// Words of a name, up to (not including) '(' or a non-name token. A known
  /// phase or while name not followed by '(' ends the run: it is a use.
  Name words() {
    Name n;
    n.span = peek().span;
    word_stack_.clear();
    while (at(TokenKind::Identifier)) {
      if (!word_stack_.empty() && peek(1).kind != TokenKind::LParen && isDefinedName(peek())) break;
      const Token& w = advance();
      word_stack_.push_back(w.text);
      n.span = n.span.to(w.span);
    }
    n.words = List<std::string_view>(arena_->copy(word_stack_.data(), word_stack_.size()),
                                     word_stack_.size());
    return n;
  }

  ElementPtr atom() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    Element* e = newElement();
    switch (peek().kind) {
      case TokenKind::Identifier: {
        // A name not followed by '(' or another name is a use whether or
        // not the file defines it (the elaborator says what it is), so the
        // table of defined names is consulted only before another name.
        if (peek(1).kind != TokenKind::LParen &&
            (peek(1).kind != TokenKind::Identifier || isDefinedName(peek()))) {
          e->kind = Element::Kind::Use;
          e->index = uses_++;
          const Token& w = advance();
          e->use.words = oneWord(w.text);
          e->use.span = e->span = w.span;
          return e;
        }
        Name name = words();
        if (at(TokenKind::LParen)) {
          e->kind = Element::Kind::Call;
          e->index = calls_++;
          e->call = call(name, e->span);
          return e;
        }
        if (name.words.size() == 1) {
          // Not a name the file defines: the elaborator says what it may be.
          e->kind = Element::Kind::Use;
          e->index = uses_++;
          e->use = name;
          e->span = e->use.span;
          return e;
        }
        Diagnostic& d = error(afterPrevious(), "expected '(' after '" + name.text() +
                                                          "', found " + found());
        Diagnostics::note(d, name.span,
                          "a behaviour call needs an argument list, even an empty one: '" +
                              name.text() + "()'; a phase or while use is one word");
        e->kind = Element::Kind::Call;
        e->index = calls_++;
        e->call.name = name;
        e->call.close = Span::at(name.span.end);
        e->span = name.span;
        return e;
      }
      case TokenKind::LBracket:
        return list(Element::Kind::StartList, TokenKind::RParen);
      case TokenKind::LParen:
        return list(Element::Kind::EndList, TokenKind::RBracket);
      case TokenKind::KwPhase: {
        e->kind = Element::Kind::Phase;
        e->phase = phase();
        if (!e->phase) return nullptr;
        e->span = e->phase->span;
        return e;
      }
      case TokenKind::KwWhile: {
        e->kind = Element::Kind::While;
        e->while_block = whileBlock();
        if (!e->while_block) return nullptr;
        e->span = e->while_block->span;
        return e;
      }
      default:
        error(peek().span, "expected a behaviour, a phase or a while, found " + found());
        return nullptr;
    }
  }

  /// The call of `name`, at the '('; `span` is set to name to ')'.
  Call call(const Name& name, Span& span) {
    Call c;
    c.name = name;
    const size_t base = arg_stack_.size();
    Span open = advance().span;  // '('
    span = name.span.to(open);
    if (at(TokenKind::RParen)) {
      c.close = advance().span;
      span = span.to(c.close);
      return c;
    }
    for (;;) {
      Arg a;
      if (at(TokenKind::Comma) || at(TokenKind::RParen)) {
        a.kind = Arg::Kind::Empty;
        a.span = Span{peek().span.begin, peek().span.begin};
      } else if (at(TokenKind::Number)) {
        const Token& n = advance();
        a.kind = Arg::Kind::Number;
        a.span = n.span;
        a.number = Number{n.number, n.unit, n.span, n.unit_span};
      } else if (at(TokenKind::Identifier)) {
        a = nameArg();
      } else {
        Diagnostic& d =
            error(peek().span, "expected an argument (a representation, a number or a "
                                      "symbol), ',' or ')', found " +
                                          found());
        Diagnostics::note(d, open, "the arguments of '" + c.name.text() + "' start here");
        c.args = takeArgs(base);
        recoverToParen(c, span);
        return c;
      }
      arg_stack_.push_back(a);
      if (accept(TokenKind::Comma)) continue;
      if (at(TokenKind::RParen)) {
        c.args = takeArgs(base);
        c.close = advance().span;
        span = span.to(c.close);
        return c;
      }
      c.args = takeArgs(base);
      Diagnostic& d = error(peek().span, "expected ',' or ')' after argument " +
                                                    std::to_string(c.args.size()) + " of '" +
                                                    c.name.text() + "', found " + found());
      Diagnostics::note(d, open, "to match this '('");
      recoverToParen(c, span);
      return c;
    }
  }

  void recoverToParen(Call& c, Span& span) {
    while (!at(TokenKind::EndOfFile) && !at(TokenKind::RParen) && !at(TokenKind::Semicolon) &&
           !at(TokenKind::RBrace) && !at(TokenKind::KwEnd)) {
      advance();
    }
    if (at(TokenKind::RParen)) {
      c.close = advance().span;
    } else {
      c.close = afterPrevious();
    }
    span = span.to(c.close);
  }

  /// NAME or NAME '.' FIELD, as an argument or a predicate operand.
  Arg nameArg() {
    Arg a;
    a.kind = Arg::Kind::Name;
    const Token& w = advance();
    a.name.words = oneWord(w.text);
    a.name.span = a.span = w.span;
    if (at(TokenKind::Dot)) {
      Span dot = advance().span;
      if (at(TokenKind::Identifier)) {
        const Token& f = advance();
        a.field = f.text;
        a.field_span = f.span;
        a.span = a.span.to(f.span);
      } else {
        error(peek().span, "expected a field name after '.', found " + found());
        a.span = a.span.to(dot);
      }
    }
    return a;
  }

  ElementPtr list(Element::Kind kind, TokenKind close) {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    Element* e = newElement();
    e->kind = kind;
    const size_t base = element_stack_.size();
    const Token& open_tok = advance();
    e->group.open = open_tok.span;
    e->span = open_tok.span;
    const char* shape = kind == Element::Kind::StartList ? "start-aligned list '[ ... )'"
                                                         : "end-aligned list '( ... ]'";
    const char* article = kind == Element::Kind::StartList ? "a " : "an ";
    const char* closer = close == TokenKind::RParen ? "')'" : "']'";
    TokenKind wrong = close == TokenKind::RParen ? TokenKind::RBracket : TokenKind::RParen;
    for (;;) {
      if (aborted_) {
        e->group.items = takeElements(base);
        return e;
      }
      if (at(close) || at(wrong)) {
        if (element_stack_.size() == base)
          error(peek().span, std::string(article) + shape + " needs at least one member");
        break;
      }
      if (!startsElement(peek().kind)) {
        Diagnostic& d = error(peek().span, std::string("expected a member of the ") +
                                                      shape + ", found " + found());
        Diagnostics::note(d, e->group.open, "the list starts here");
        break;
      }
      ElementPtr item = chain();
      if (!item) break;
      element_stack_.push_back(item);
      if (accept(TokenKind::Comma)) continue;
      if (at(close) || at(wrong)) break;
      Diagnostic& d = error(afterPrevious(), std::string("expected ',' or ") + closer +
                                                        " in the " + shape + ", found " + found());
      Diagnostics::note(d, e->group.open, std::string("to match this '") +
                                        (kind == Element::Kind::StartList ? "[" : "(") + "'");
      break;
    }
    e->group.items = takeElements(base);
    if (aborted_) return e;
    if (at(close)) {
      e->group.close = advance().span;
    } else if (at(wrong)) {
      Diagnostic& d = error(peek().span, std::string(article) + shape + " ends with " + closer +
                                             ", found " + found());
      Diagnostics::note(d, e->group.open, "the list starts here");
      e->group.close = advance().span;
    } else {
      // Skip to the closer if it is on this statement; else leave it.
      size_t k = pos_;
      while (tok(k).kind != TokenKind::EndOfFile && tok(k).kind != TokenKind::Semicolon &&
             tok(k).kind != TokenKind::RBrace && tok(k).kind != close)
        ++k;
      if (tok(k).kind == close) {
        pos_ = k;
        e->group.close = advance().span;
      } else {
        e->group.close = afterPrevious();
      }
    }
    e->span = e->span.to(e->group.close);
    return e;
  }

  /// `{ sequence }` into `body`; returns false if the '{' is missing.
  bool block(const char* what, const Name& name, Sequence& body, Span& open, Span& close) {
    if (!at(TokenKind::LBrace)) {
      error(peek().span, std::string("expected '{' to begin the body of ") + what + " '" +
                                    name.text() + "', found " + found());
      return false;
    }
    open = advance().span;
    body = sequence(TokenKind::RBrace);
    if (aborted_) return true;
    if (at(TokenKind::RBrace)) {
      close = advance().span;
    } else {
      Diagnostic& d = error(peek().span, std::string("expected '}' to end the body of ") +
                                                    what + " '" + name.text() + "', found " +
                                                    found());
      LineCol lc = diags_.source().lineCol(open.begin);
      Diagnostics::note(d, open, "to match this '{' at line " + std::to_string(lc.line));
      close = afterPrevious();
    }
    return true;
  }

  bool definitionName(const char* what, Name& name) {
    if (!at(TokenKind::Identifier)) {
      error(peek().span, std::string("expected the name of the ") + what + " after '" +
                                    what + "', found " + found());
      return false;
    }
    const Token& w = advance();
    name.words = oneWord(w.text);
    name.span = w.span;
    if (at(TokenKind::Identifier)) {
      error(peek().span, std::string("a ") + what + " name is one word; found '" +
                                    std::string(peek().text) + "' after '" + std::string(w.text) +
                                    "'");
      while (at(TokenKind::Identifier)) advance();
    }
    return true;
  }

  PhaseDef* phase() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    PhaseDef* p = arena_->make<PhaseDef>();
    p->index = definitions_++;
    Span kw = advance().span;
    if (!definitionName("phase", p->name)) {
      skipStatement();
      return nullptr;
    }
    if (!block("phase", p->name, p->body, p->open, p->close)) {
      skipStatement();
      return nullptr;
    }
    p->span = kw.to(p->close);
    return p;
  }

  WhileDef* whileBlock() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    WhileDef* w = arena_->make<WhileDef>();
    w->index = definitions_++;
    Span kw = advance().span;
    if (!definitionName("while", w->name)) {
      skipStatement();
      return nullptr;
    }
    if (!block("while", w->name, w->body, w->open, w->close)) {
      skipStatement();
      return nullptr;
    }
    w->span = kw.to(w->close);
    if (aborted_) return w;
    if (!at(TokenKind::KwEnsure)) {
      Diagnostic& d = error(afterPrevious(), "expected 'ensure ( ... )' after the body "
                                                    "of while '" +
                                                        w->name.text() + "', found " + found());
      Diagnostics::note(d, w->name.span, "an empty clause is written 'ensure ()'");
      return w;
    }
    ensure(*w);
    return w;
  }

  // --- ensure clauses ---------------------------------------------------------
  void ensure(WhileDef& w) {
    EnsureClause& c = w.ensure;
    Span kw = advance().span;
    c.span = kw;
    if (!at(TokenKind::LParen)) {
      error(peek().span, "expected '(' after 'ensure', found " + found());
      return;
    }
    Span open = advance().span;
    if (at(TokenKind::Number)) {
      TokenKind next = peek(1).kind;
      bool operand = isComparison(next) || next == TokenKind::AndAnd || next == TokenKind::OrOr ||
                     next == TokenKind::KwAnd || next == TokenKind::KwOr;
      if (!operand) {
        const Token& n = advance();
        c.period = Number{n.number, n.unit, n.span, n.unit_span};
      }
    }
    bool quiet = false;  // an error inside already said what is wrong
    if (!at(TokenKind::RParen)) {
      PredicatePtr p = orExpr();
      if (aborted_) return;
      if (p) {
        split(p, c);
      } else {
        quiet = true;
      }
    }
    if (at(TokenKind::RParen)) {
      c.span = kw.to(advance().span);
    } else if (quiet) {
      int nesting = 0;
      while (!at(TokenKind::EndOfFile) && !at(TokenKind::Semicolon) && !at(TokenKind::RBrace) &&
             !at(TokenKind::KwEnd)) {
        if (at(TokenKind::LParen)) ++nesting;
        if (at(TokenKind::RParen) && nesting-- == 0) {
          advance();
          break;
        }
        advance();
      }
      c.span = kw.to(afterPrevious());
    } else {
      Diagnostic& d = error(peek().span,
                                   "expected ')' to end the ensure clause, found " + found());
      Diagnostics::note(d, open, "to match this '('");
      while (!at(TokenKind::EndOfFile) && !at(TokenKind::RParen) && !at(TokenKind::Semicolon) &&
             !at(TokenKind::RBrace) && !at(TokenKind::KwEnd))
        advance();
      if (at(TokenKind::RParen)) advance();
      c.span = kw.to(afterPrevious());
    }
    w.span = w.span.to(c.span);
  }

  /// Moves the top-level behaviour conjuncts into c.behaviours; what is left
  /// is the boolean predicate.
  void split(PredicatePtr p, EnsureClause& c) {
    std::vector<PredicatePtr> conjuncts;
    flatten(p, conjuncts);
    std::vector<PredicatePtr> rest;
    std::vector<EnsureBehaviour> behaviours;
    for (PredicatePtr q : conjuncts) {
      if (q->kind == Predicate::Kind::Behaviour) {
        behaviours.push_back(*q->behaviour);
      } else {
        rejectNestedBehaviours(*q);
        rest.push_back(q);
      }
    }
    c.behaviours = List<EnsureBehaviour>(arena_->copy(behaviours.data(), behaviours.size()),
                                         behaviours.size());
    for (PredicatePtr q : rest) {
      if (!c.predicate) {
        c.predicate = q;
        continue;
      }
      c.predicate = binary(Predicate::Kind::And, c.predicate, q);
    }
  }
  static void flatten(PredicatePtr p, std::vector<PredicatePtr>& out) {
    if (p->kind == Predicate::Kind::And) {
      for (PredicatePtr ch : p->children) flatten(ch, out);
      return;
    }
    out.push_back(p);
  }
  void rejectNestedBehaviours(const Predicate& p) {
    if (p.kind == Predicate::Kind::Behaviour) {
      error(p.span, "ensure behaviours (" + quote(p.span) +
                               ") must be joined to the clause with '&&', not nested under "
                               "'||' or '!'");
      return;
    }
    for (const auto& ch : p.children) rejectNestedBehaviours(*ch);
  }

  PredicatePtr binary(Predicate::Kind kind, PredicatePtr lhs, PredicatePtr rhs) {
    Predicate* p = arena_->make<Predicate>();
    p->kind = kind;
    p->span = lhs->span.to(rhs->span);
    PredicatePtr both[] = {lhs, rhs};
    p->children = List<PredicatePtr>(arena_->copy(both, 2), 2);
    return p;
  }

  PredicatePtr orExpr() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    PredicatePtr lhs = andExpr();
    while (lhs && (at(TokenKind::OrOr) || at(TokenKind::KwOr))) {
      advance();
      PredicatePtr rhs = andExpr();
      if (!rhs) return nullptr;
      lhs = binary(Predicate::Kind::Or, lhs, rhs);
    }
    return lhs;
  }

  PredicatePtr andExpr() {
    PredicatePtr lhs = unary();
    while (lhs && (at(TokenKind::AndAnd) || at(TokenKind::KwAnd))) {
      advance();
      PredicatePtr rhs = unary();
      if (!rhs) return nullptr;
      lhs = binary(Predicate::Kind::And, lhs, rhs);
    }
    return lhs;
  }

  PredicatePtr behaviourTerm(Span bang, bool prohibited) {
    Predicate* p = arena_->make<Predicate>();
    p->kind = Predicate::Kind::Behaviour;
    p->behaviour = arena_->make<EnsureBehaviour>();
    Name name = words();
    if (!at(TokenKind::LParen)) {
      Diagnostic& d = error(afterPrevious(), "expected '(' after '" + name.text() +
                                                        "', found " + found());
      Diagnostics::note(d, name.span,
                        "an ensure behaviour is a call, e.g. '" + name.text() + "()'");
      return nullptr;
    }
    p->behaviour->index = calls_++;
    p->behaviour->call = call(name, p->behaviour->call_span);
    p->behaviour->prohibited = prohibited;
    p->behaviour->span = prohibited ? bang.to(p->behaviour->call_span) : p->behaviour->call_span;
    p->span = p->behaviour->span;
    return p;
  }

  PredicatePtr operand() {
    Predicate* p = arena_->make<Predicate>();
    p->kind = Predicate::Kind::Operand;
    if (at(TokenKind::Number)) {
      const Token& n = advance();
      p->operand.kind = Arg::Kind::Number;
      p->operand.span = n.span;
      p->operand.number = Number{n.number, n.unit, n.span, n.unit_span};
    } else if (at(TokenKind::Identifier)) {
      p->operand = nameArg();
    } else {
      error(peek().span, "expected a representation, a symbol or a number, found " +
                                    found());
      return nullptr;
    }
    p->span = p->operand.span;
    return p;
  }

  PredicatePtr unary() {
    Depth depth(*this);
    if (!depth.ok()) return nullptr;
    switch (peek().kind) {
      case TokenKind::Bang: {
        Span bang = advance().span;
        // `!B()` / `!raise mast()` is a prohibited behaviour; `!flag` negates a field.
        if (at(TokenKind::Identifier) &&
            (peek(1).kind == TokenKind::LParen || peek(1).kind == TokenKind::Identifier))
          return behaviourTerm(bang, true);
        PredicatePtr inner = unary();
        if (!inner) return nullptr;
        Predicate* p = arena_->make<Predicate>();
        p->kind = Predicate::Kind::Not;
        p->span = bang.to(inner->span);
        p->children = List<PredicatePtr>(arena_->copy(&inner, 1), 1);
        return p;
      }
      case TokenKind::LParen: {
        Span open = advance().span;
        PredicatePtr inner = orExpr();
        if (!inner) return nullptr;
        if (!at(TokenKind::RParen)) {
          Diagnostic& d = error(peek().span, "expected ')' in the predicate, found " +
                                                        found());
          Diagnostics::note(d, open, "to match this '('");
          return nullptr;
        }
        inner->span = open.to(advance().span);
        return inner;
      }
      case TokenKind::Identifier:
        if (peek(1).kind == TokenKind::Identifier || peek(1).kind == TokenKind::LParen)
          return behaviourTerm(Span{}, false);
        [[fallthrough]];
      case TokenKind::Number: {
        PredicatePtr lhs = operand();
        if (!lhs) return nullptr;
        if (!isComparison(peek().kind)) return lhs;
        const Token& op = advance();
        PredicatePtr rhs = operand();
        if (!rhs) return nullptr;
        auto p = binary(Predicate::Kind::Compare, lhs, rhs);
        p->op = comparisonOp(op.kind);
        p->op_span = op.span;
        if (isComparison(peek().kind)) {
          error(peek().span,
                       "comparisons cannot be chained; join them with '&&' (e.g. 'a < b && b < "
                       "c')");
          return nullptr;
        }
        return p;
      }
      default:
        error(peek().span,
                     "expected an ensure behaviour, '!', a comparison or '(' in the ensure "
                     "clause, found " +
                         found());
        return nullptr;
    }
  }

  TokenBuffer& toks_;
  const SourceFile* prescan_;
  LexerLimits lexer_limits_;
  bool prescanned_ = false;
  Diagnostics& diags_;
  ParserLimits limits_;
  size_t pos_ = 0;
  size_t depth_ = 0;
  bool aborted_ = false;
  Diagnostic discarded_;
  std::unordered_set<std::string_view> defined_;  // views into the source text

  // The tree: its arena, the numbering of its nodes, and the lists being
  // read (a list's members go on a stack until it is complete, then into
  // the arena, so nested lists need no vector each).
  std::shared_ptr<Arena> arena_;
  uint32_t calls_ = 0, uses_ = 0, definitions_ = 0;
  std::vector<ElementPtr> element_stack_;
  std::vector<Arg> arg_stack_;
  std::vector<std::string_view> word_stack_;

  Element* newElement() { return arena_->make<Element>(); }
  List<ElementPtr> takeElements(size_t base) {
    const size_t n = element_stack_.size() - base;
    List<ElementPtr> list(arena_->copy(element_stack_.data() + base, n), n);
    element_stack_.resize(base);
    return list;
  }
  List<Arg> takeArgs(size_t base) {
    const size_t n = arg_stack_.size() - base;
    List<Arg> list(arena_->copy(arg_stack_.data() + base, n), n);
    arg_stack_.resize(base);
    return list;
  }
  List<std::string_view> oneWord(std::string_view w) {
    return List<std::string_view>(arena_->copy(&w, 1), 1);
  }
};

}  // namespace

ast::Mission parse(const std::vector<Token>& tokens, Diagnostics& diags,
                   const ParserLimits& limits) {
  if (tokens.empty() || tokens.back().kind != TokenKind::EndOfFile) {
    std::vector<Token> owned = tokens;
    Token eof;
    eof.kind = TokenKind::EndOfFile;
    const uint32_t end = tokens.empty() ? 0 : tokens.back().span.end;
    eof.span = Span{end, end};
    owned.push_back(eof);
    return parse(owned, diags, limits);
  }
  TokenBuffer buffer(tokens);
  Parser p(buffer, nullptr, LexerLimits{}, diags, limits);
  return p.parse();
}

ast::Mission parse(const SourceFile& source, Diagnostics& diags, const LexerLimits& lexer,
                   const ParserLimits& parser, size_t* tokens) {
  // The lexer's problems come before the parser's, as when the whole text is
  // lexed first: each reports into its own list while the parser pulls
  // tokens, and the two are added to `diags` in that order at the end.
  Diagnostics lexed(source, diags.maxErrors());
  Diagnostics parsed(source, diags.maxErrors());
  Lexer lx(source, &lexed, lexer);
  ast::Mission m;
  {
    TokenBuffer buffer(lx);
    Parser p(buffer, &source, lexer, parsed, parser);
    m = p.parse();
    buffer.drain();
  }
  if (tokens != nullptr) *tokens = lx.count();
  diags.append(lexed);
  diags.append(parsed);
  return m;
}

}  // namespace sstar::mission
