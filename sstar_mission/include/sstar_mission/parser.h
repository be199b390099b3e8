// The parser of the S* mission language: hand-written recursive descent
// over the lexer's tokens, following the grammar in docs/language.md.
//
// It reports every syntax error it can find in one run: after an error it
// skips to the next ';', '}' or 'end' and goes on. It never throws on bad
// input; nesting deeper than ParserLimits::max_depth is an error that ends
// parsing.
#pragma once

#include <vector>

#include "sstar_mission/ast.h"
#include "sstar_mission/diagnostics.h"
#include "sstar_mission/lexer.h"

namespace sstar::mission {

struct ParserLimits {
  size_t max_depth = 200;  ///< nesting of lists, connectors, blocks and parentheses
};

/// Parses a whole mission file: optional declarations, then `start ... end`.
ast::Mission parse(const std::vector<Token>& tokens, Diagnostics& diags,
                   const ParserLimits& limits = {});

/// Lexes and parses `source`, pulling tokens from the lexer as it goes (the
/// diagnostics are the same, in the same order, as lexing first). `tokens`,
/// if set, receives how many tokens the text has (lex(source).size()).
ast::Mission parse(const SourceFile& source, Diagnostics& diags, const LexerLimits& lexer = {},
                   const ParserLimits& parser = {}, size_t* tokens = nullptr);

}  // namespace sstar::mission
